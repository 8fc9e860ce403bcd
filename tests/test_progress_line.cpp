// tools::progress_line, the text of the CLI's progress display: exact strings.
#include <gtest/gtest.h>

#include "meshdenoise_tools/progress_line.h"

using meshdenoise::Progress;
using meshdenoise::tools::progress_line;

TEST(ProgressLine, BarIterationAndTimeLeft) {
  // Half-way at 0.25 s per iteration: 35 iterations left.
  EXPECT_EQ(progress_line(Progress{"normals", 35, 70, 0.00125}, 12.34, 0.25),
            "normals [##########----------] 35/70, residual 0.00125, 12.3 s, ~9 s left");
  EXPECT_EQ(progress_line(Progress{"vertices", 3, 30, 0.5}, 20.0, 0.5, 10),
            "vertices [#---------] 3/30, residual 0.5, 20.0 s, ~14 s left");
  // The rate not known yet (the stage's first report): no estimate.
  EXPECT_EQ(progress_line(Progress{"vertices", 1, 30, 0.5}, 20.0, -1.0, 10),
            "vertices [----------] 1/30, residual 0.5, 20.0 s");
}

TEST(ProgressLine, NoBoundNoBar) {
  // Stage "auto" does not know its number of steps.
  EXPECT_EQ(progress_line(Progress{"auto", 3, 0, 0.0}, 1.25, 0.4), "auto step 3, 1.2 s");
}

TEST(ProgressLine, NoEstimateAtTheEnds) {
  EXPECT_EQ(progress_line(Progress{"normals", 70, 70, 0.0}, 5.0, 0.1, 4),
            "normals [####] 70/70, residual 0, 5.0 s");
  EXPECT_EQ(progress_line(Progress{"positions", 0, 8, 1.0}, 0.0, 0.0, 4),
            "positions [----] 0/8, residual 1, 0.0 s");
}
