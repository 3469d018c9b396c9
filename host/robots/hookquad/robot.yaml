# hookquad: hycol's bundled quadruped (primitives only, no external files).
# The default robot of ./run demo.
name: hookquad
urdf: hookquad.urdf
joints: [FL_HAA, FL_HFE, FL_KFE, FR_HAA, FR_HFE, FR_KFE,
         HL_HAA, HL_HFE, HL_KFE, HR_HAA, HR_HFE, HR_KFE]
sampling_range:
  default: [-pi, pi]
# The right shoulder is the left one mirrored through the sagittal plane:
# HAA turns the other way, HFE the same (`hycol mirror`).
joint_space:
  FR_UPPER_LEG|base_link: {mirror_of: FL_UPPER_LEG|base_link, signs: [-1, 1]}
