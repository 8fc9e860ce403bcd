// The longer vertex stage for tangential noise (reads_tangential_noise, estimate.h): auto's
// choice (choose_options.cpp) and the trial's candidates (select_options.cpp), so that the trial
// scores the options that then run. Written here once.
#pragma once

#include <algorithm>
#include <variant>

#include "meshdenoise/methods.h"

namespace meshdenoise::detail {

// Tangential noise (random directions) is left in place by the 30 iterations of Zhang et al.'s
// vertex stage, which are far from its fixed point; 100 relax more of it. Measured on 42
// random-direction inputs (docs/methods/auto.md, "Tangential noise"): 0.907x the MSAE, one input
// worse by more than 5 % (part at 0.3, 1.11x). Noise along the normals reads a share of 0-0.01
// and keeps 30: there the fixed point is 3-19 % worse (docs/methods/vertex-update.md). Impulsive
// noise, excluded by its tails, lost 3-11 % with the longer stage; random directions at 0.1,
// excluded by the level, lost 1.03x (21 inputs, 5 worse by more than 5 %); from random 0.3
// (0.155-0.2) on it gained.
inline constexpr int kTangentialVertexIterations = 100;

/// Raises a Zhang et al. vertex stage (ASO's, bnf-global's) to at least
/// kTangentialVertexIterations and returns its iterations; 0 for any other vertex stage.
inline int lengthen_vertex_stage(MethodOptions& options) {
  VertexUpdateOptions* v = nullptr;
  if (auto* a = std::get_if<AsoOptions>(&options)) v = &a->vertex;
  else if (auto* g = std::get_if<BnfGlobalOptions>(&options)) v = &g->vertex;
  if (!v || v->scheme != VertexUpdateScheme::Zhang2018) return 0;
  v->iterations = std::max(v->iterations, kTangentialVertexIterations);
  return v->iterations;
}

}  // namespace meshdenoise::detail
