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
# Solo-12's published capsules, only compared with the fitted ones by
# `hycol capsules` (not used as collision models). Frames are the link frames
# of the URDF; FL_LOWER_LEG's body includes FL_FOOT (fixed FL_ANKLE joint).
reference_capsules:
  FL_UPPER_LEG: {a: [0, 0.0165, 0], b: [0, 0.0165, -0.158], radius: 0.025}
  FR_UPPER_LEG: {a: [0, -0.0165, 0], b: [0, -0.0165, -0.158], radius: 0.025}
  HL_UPPER_LEG: {a: [0, 0.0165, 0], b: [0, 0.0165, -0.158], radius: 0.025}
  HR_UPPER_LEG: {a: [0, -0.0165, 0], b: [0, -0.0165, -0.158], radius: 0.025}
  FL_LOWER_LEG: {a: [0, 0.008, 0], b: [0, 0.008, -0.16], radius: 0.015}
  FR_LOWER_LEG: {a: [0, -0.008, 0], b: [0, -0.008, -0.16], radius: 0.015}
  HL_LOWER_LEG: {a: [0, 0.008, 0], b: [0, 0.008, -0.16], radius: 0.015}
  HR_LOWER_LEG: {a: [0, -0.008, 0], b: [0, -0.008, -0.16], radius: 0.015}
# The four shoulders are mirror images: q_R(FR) = (-HAA, HFE) of FL's, the
# hind legs mirror the front ones front to back (HFE, KFE flip). `hycol
# mirror` derives their models from FL's and checks them on their own samples.
# The lower legs against the base: the triage's capsules (the base as 4)
# lose ~6.5 % of the free range each, FL's 3-D network [6,16,8,1] 3.25 % with
# its empirical offset, so `hycol generate` takes the network (docs/generate.md).
# Its certificate does not converge in 3-D (0.245 rad, 10.3 % lost after
# 2,000,000 checks), hence `offset: empirical` (0 false negatives on 1,000,000
# held-out configurations for FL and, with FL's offset, for each mirror).
joint_space:
  FR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [-1, 1]}
  HL_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [1, -1]}
  HR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [-1, -1]}
  FL_LOWER_LEG|base_link: {offset: empirical}
  FR_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [-1, 1, 1]}
  HL_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [1, -1, -1]}
  HR_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [-1, -1, -1]}
# The firmware model (`hycol generate`, docs/generate.md): FL's trained
# shoulder network (the other shoulders are its mirrors), the safety gains and
# the torque limit: the URDF's effort 1000 is a placeholder, Solo-12's motors
# give about 2.7 N m.
models: models
safety:
  capsule: {d0: 0.02, ke: 100.0, kv: 1.0}
  joint_space: {d0: 0.2, ke: 2.0, kv: 0.05, offset: certified}
  torque_limit: 2.7
# The torque-safety gateway's CAN buses and motor drivers (docs/can.md).
can: can.yaml
