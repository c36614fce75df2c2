<?xml version="1.0"?>
<!-- A six-axis arm like the CRS F3, from the CRS A465's modified-DH rows (alpha, a, d, theta
     offset; mm, deg): each joint origin is RotX(alpha) TransX(a) TransZ(d) RotZ(offset), in metres
     as URDF requires. The tool (jaw tip centre), camera and laser are fixed frames on the flange. -->
<robot name="crs_f3_like">
  <link name="base"/>
  <link name="link1"/>
  <joint name="joint1" type="revolute"><parent link="base"/><child link="link1"/><origin xyz="0.000000000 0.000000000 0.330000000" rpy="0.000000000000 -0.000000000000 0.000000000000"/><axis xyz="0 0 1"/><limit lower="-3.054326191" upper="3.054326191" effort="100" velocity="3.0"/></joint>
  <link name="link2"/>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="0.000000000000 -1.570796326795 -1.570796326795"/><axis xyz="0 0 1"/><limit lower="-1.570796327" upper="1.570796327" effort="100" velocity="3.0"/></joint>
  <link name="link3"/>
  <joint name="joint3" type="revolute"><parent link="link2"/><child link="link3"/><origin xyz="0.305000000 0.000000000 0.000000000" rpy="0.000000000000 -0.000000000000 -1.570796326795"/><axis xyz="0 0 1"/><limit lower="-1.919862177" upper="1.919862177" effort="100" velocity="3.0"/></joint>
  <link name="link4"/>
  <joint name="joint4" type="revolute"><parent link="link3"/><child link="link4"/><origin xyz="0.000000000 0.330000000 0.000000000" rpy="-1.570796326795 -0.000000000000 0.000000000000"/><axis xyz="0 0 1"/><limit lower="-3.141592654" upper="3.141592654" effort="100" velocity="3.0"/></joint>
  <link name="link5"/>
  <joint name="joint5" type="revolute"><parent link="link4"/><child link="link5"/><origin xyz="0.000000000 0.000000000 0.000000000" rpy="1.570796326795 -0.000000000000 0.000000000000"/><axis xyz="0 0 1"/><limit lower="-1.832595715" upper="1.832595715" effort="100" velocity="3.0"/></joint>
  <link name="link6"/>
  <joint name="joint6" type="revolute"><parent link="link5"/><child link="link6"/><origin xyz="0.000000000 0.076000000 0.000000000" rpy="1.570796326795 0.000000000000 3.141592653590"/><axis xyz="0 0 1"/><limit lower="-3.141592654" upper="3.141592654" effort="100" velocity="3.0"/></joint>
  <link name="flange"/>
  <joint name="flange_fixed" type="fixed"><parent link="link6"/><child link="flange"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
  <link name="tool"/>
  <joint name="tool_fixed" type="fixed"><parent link="flange"/><child link="tool"/><origin xyz="0 0 0.180" rpy="0 0 0"/></joint>
  <link name="camera"/>
  <joint name="camera_fixed" type="fixed"><parent link="flange"/><child link="camera"/><origin xyz="0.070 0 0.050" rpy="0 0 0"/></joint>
  <!-- The line laser: the light fans out from this frame's origin in its x-z plane (normal along
       its y), tilted 24.8 degrees about x so the sheet crosses the optical axis 286 mm out. -->
  <link name="laser"/>
  <joint name="laser_fixed" type="fixed"><parent link="flange"/><child link="laser"/><origin xyz="0.070 -0.108955 0.100287" rpy="-0.432408 0 0"/></joint>
</robot>
