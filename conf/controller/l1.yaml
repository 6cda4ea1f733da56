# L1 adaptive augmentation of the geometric controller (L1Quad, Wu et al. 2023;
# quadnn/controllers/l1.py): state predictor, piecewise-constant adaptation, low-pass filter.
# Restates the defaults of L1Options (a test keeps them equal).
name: l1
options:
  a_v: 5.0               # 1/s, predictor pole (translational)
  a_Omega: 5.0           # 1/s, predictor pole (rotational)
  Ts: 0.0                # s, adaptation sample time (0: one control period)
  bandwidth_force: 10.0  # rad/s, low-pass filter of sigma_f
  bandwidth_moment: 10.0 # rad/s, low-pass filter of sigma_M
  compensate: full       # full | matched (b3 force component and moments only, as L1Quad)
