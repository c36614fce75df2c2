// Files a command reads, as untrusted input: only regular files are opened (a FIFO, a device, a
// socket or a folder is refused by name before any read, so nothing blocks on it), and a file is
// read whole only up to a stated size.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace beamgrasp::io {

// InputError naming `file` unless it is a regular file (symbolic links followed). `what` is the
// kind of file expected ("JSON file", "mesh file"); `key`, when given, where it was referenced.
void require_regular_file(const std::filesystem::path& file, const std::string& what, const std::string& key = "");

// The bytes of `file` after the check above, made again on the opened descriptor (O_NONBLOCK: a
// FIFO swapped in between still cannot block). Over `max_bytes`: InputError naming the limit.
std::string read_regular_file(const std::filesystem::path& file, const std::string& what, std::int64_t max_bytes);

}  // namespace beamgrasp::io
