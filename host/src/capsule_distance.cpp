// The double (host reference) and float (firmware mirror) instantiations of
// capsule_distance_impl.hpp; other translation units see them as extern.
#include "hycol/capsule_distance.hpp"

namespace hycol {

template SegmentClosestPoints<double> closest_points_segments<double>(const Eigen::Vector3d&, const Eigen::Vector3d&,
                                                                      const Eigen::Vector3d&, const Eigen::Vector3d&);
template SegmentClosestPoints<float> closest_points_segments<float>(const Eigen::Vector3f&, const Eigen::Vector3f&,
                                                                    const Eigen::Vector3f&, const Eigen::Vector3f&);
template CapsuleDistance<double> capsule_distance<double>(const Capsule<double>&, const Capsule<double>&);
template CapsuleDistance<float> capsule_distance<float>(const Capsule<float>&, const Capsule<float>&);

}  // namespace hycol
