# Solo-12 (LAAS-CNRS / ODRI), from example-robot-data (BSD-3).
# Paths are relative to this file: the package root below is
# ../shared/robots/example-robot-data relative to the repository root.
# Override it with: hycol ... --package-path example-robot-data=DIR
name: solo12
urdf: package://example-robot-data/robots/solo_description/robots/solo12.urdf
srdf: package://example-robot-data/robots/solo_description/srdf/solo.srdf
package_paths:
  example-robot-data: ../../../../shared/robots/example-robot-data
joints: [FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE,
         HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE]
# The URDF limits (±10 rad) are placeholders; the paper samples [-pi, pi].
sampling_range:
  default: [-pi, pi]
