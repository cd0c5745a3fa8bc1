# Destaco TP-30 tool changer pair (master plate on robot 1's flange, tool plate on robot 2's), as
# used in Gaspar et al. 2018. Locked together the pair is about 25.8 mm long (paper Table 1: the
# mean z offset of flange 2 in flange 1 is 25.82 mm). Masses and the 32 mm radius are
# approximations of the catalogue part (TP-30: ~0.2 kg master, ~0.15 kg tool plate); each half
# is simulated as a solid cylinder from its flange along the flange's +z axis.
name: destaco_tp30_pair
description: Destaco TP-30 master + tool plate, locked
radius_m: 0.032
master:
  part: TP-30 master plate
  mass_kg: 0.20
  length_m: 0.0129
tool:
  part: TP-30 tool plate
  mass_kg: 0.15
  length_m: 0.0129
