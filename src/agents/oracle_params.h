#ifndef FWUAV_AGENTS_ORACLE_PARAMS_H_
#define FWUAV_AGENTS_ORACLE_PARAMS_H_

namespace fwuav {

// How a UAV's update refines its best coarse-grid point on the fine (r_inc, h_inc) grid.
enum class OracleRefine {
  kWindow,  // every fine point within one coarse step of it
  kClimb,   // the window, then steps to the best of the 8 fine neighbours while one improves
};

// Settings of the oracle's search (config table [oracle], model.md §6).
struct OracleParams {
  int rounds = 3;    // cap on the passes of coordinate ascent (it stops when no UAV moves)
  int restarts = 0;  // seeded random starts beside the two fixed ones
  OracleRefine refine = OracleRefine::kWindow;
  double coarse_radius_step_m = 50.0;  // coarse grid before the fine (r_inc) refinement
  double coarse_height_step_m = 20.0;  // coarse grid before the fine (h_inc) refinement
  int exhaustive_max_uavs = 1;         // fleets this small get a full search of the grid
};

}  // namespace fwuav

#endif  // FWUAV_AGENTS_ORACLE_PARAMS_H_
