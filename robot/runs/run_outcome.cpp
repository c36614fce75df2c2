#include "robot/runs/run_outcome.hpp"

namespace beamgrasp::robot {

const char* run_stage_name(RunStage stage) {
  switch (stage) {
    case RunStage::None: return "";
    case RunStage::Calibrate: return "calibrate";
    case RunStage::Acquire: return "acquire";
    case RunStage::Model: return "model";
    case RunStage::Plan: return "plan";
    case RunStage::Pick: return "pick";
    case RunStage::Truth: return "truth";
  }
  return "";
}

RunStage run_stage_of(CycleStage stage) {
  switch (stage) {
    case CycleStage::Acquire: return RunStage::Acquire;
    case CycleStage::Model: return RunStage::Model;
    case CycleStage::Plan: return RunStage::Plan;
    case CycleStage::Pick: return RunStage::Pick;
  }
  return RunStage::None;
}

}  // namespace beamgrasp::robot
