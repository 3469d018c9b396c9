# hookquad: hycol's bundled quadruped (primitives only, no external files).
# The default robot of ./run demo.
name: hookquad
urdf: hookquad.urdf
joints: [FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE,
         HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE]
sampling_range:
  default: [-pi, pi]
# Body and legs are symmetric through the sagittal (y) and frontal (x)
# planes, so every shoulder and knee is FL's mirrored (`hycol mirror` checks
# each on its own samples): through the sagittal plane (FR) HAA turns the
# other way, through the frontal plane (HL) HFE and KFE do, HR both. Only FL's
# shoulder and knee are trained (models/), and FL's lower leg against the
# body (3-D, [6,16,8,1]): `hycol generate` takes it over the capsules, which
# lose ~23 % of the free range each, against its 4.4 %. Its certificate does
# not converge in 3-D (0.24 rad after 2,000,000 checks), hence `offset:
# empirical`, the largest of FL's and the mirrors' own checks (models/FR_...,
# HL_..., HR_LOWER_LEG+base_link.json: `hycol mirror`'s files).
joint_space:
  FR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [-1, 1]}
  HL_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [1, -1]}
  HR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [-1, -1]}
  FR_LOWER_LEG|FR_UPPER_LEG: {mirror_of: FL_LOWER_LEG|FL_UPPER_LEG, signs: [1]}
  HL_LOWER_LEG|HL_UPPER_LEG: {mirror_of: FL_LOWER_LEG|FL_UPPER_LEG, signs: [-1]}
  HR_LOWER_LEG|HR_UPPER_LEG: {mirror_of: FL_LOWER_LEG|FL_UPPER_LEG, signs: [-1]}
  FL_LOWER_LEG|base_link: {offset: empirical}
  FR_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [-1, 1, 1]}
  HL_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [1, -1, -1]}
  HR_LOWER_LEG|base_link: {mirror_of: FL_LOWER_LEG|base_link, signs: [-1, -1, -1]}
# The firmware model (`hycol generate`, docs/generate.md): the trained
# networks, the safety gains; torque limits are the URDF's effort limits
# (2.7 N m, the motors' peak).
models: models
safety:
  capsule: {d0: 0.02, ke: 100.0, kv: 1.0}
  joint_space: {d0: 0.2, ke: 2.0, kv: 0.05, offset: certified}
# The torque-safety gateway's CAN buses and motor drivers (docs/can.md).
can: can.yaml
