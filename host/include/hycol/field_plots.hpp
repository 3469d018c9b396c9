// Pictures of a 2-D learned joint-space distance, after Fig. 5 of Noël et al.
// (ICRA 2021): the ground truth d_S, the model's d̂, |d̂ − d_S|, where the
// conservative classification d̂ − offset > 0 loses range (false positives)
// or misses collisions (false negatives), and d̂ against d_S on test points.
//
// The fields are PNGs with one pixel per grid node (enlarged by an integer
// factor, nearest neighbour, so that nodes stay visible as cells); the page
// fig5.svg refers to them by relative name, so the folder can be moved whole.
//
// Colours:
//   signed fields  diverging, symmetric about 0 and shared by d_S and d̂ so
//                  the two panels compare: red colliding, white 0, blue free;
//                  the nodes nearest the zero level are near black (30,30,30)
//   error          viridis-like sequential, 0 to max |d̂ − d_S| over the grid
//   classification true free / predicted free       light grey (200,200,200)
//                  true collision / predicted coll.  dark grey  (80,80,80)
//                  false positive (lost range)       orange     (255,140,0)
//                  false negative (missed collision) magenta    (255,0,255)
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "hycol/distance_model.hpp"
#include "hycol/distance_set.hpp"

namespace hycol {

struct FieldPlotInput {
  const DistanceModel* model = nullptr;  // 2-D
  const DistanceGrid* truth = nullptr;   // 2-D grid of d_S (signed: < 0 colliding)
  // Test configurations with their true d_S, for the scatter; at most about
  // 20,000 are plotted (every k-th, so the picture is reproducible).
  const DistanceSet* test = nullptr;
  double offset = 0;                     // predicted free iff d̂ − offset > 0
  std::vector<std::string> joint_names;  // axis labels, joint 0 then joint 1
  std::string title;                     // e.g. "solo12 base_link|FL_UPPER_LEG [4,20,1]"
};

// Writes into `dir` (which must exist), each file atomically:
//   fig5_truth.png, fig5_model.png, fig5_error.png, fig5_classification.png
//     joint 0 to the right, joint 1 upwards; the larger side at least 400 px
//   fig5_scatter.svg  d̂ against d_S, the diagonal and the offset line
//   fig5.svg          the 2x3 page: the four PNGs, the scatter, colour bars,
//                     the classification counts and the model's size
// Returns the paths written (dir joined with the names above, in that order).
// Throws InputError ("plots: ...") for a model that is not 2-D, a grid that is
// not 2-D or whose values do not match its resolution, non-finite data or not
// two joint names; RuntimeFailure when dir is not a folder, the model returns
// a non-finite distance or a file cannot be written.
std::vector<std::string> write_field_plots(const std::string& dir, const FieldPlotInput& input);

// An 8-bit RGB image (rows top to bottom, width * height * 3 bytes) encoded as
// PNG. Throws InputError when the sizes disagree, RuntimeFailure when libpng
// fails.
std::string encode_png(int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace hycol
