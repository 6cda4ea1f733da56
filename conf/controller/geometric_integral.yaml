# Geometric PID (Goodarzi, Lee & Lee 2015; quadnn/controllers/integral.py): integral terms on
# e_v + c1 e_x and e_Omega + c2 e_R, clamped (anti-windup). Restates the defaults of
# IntegralOptions (a test keeps them equal); override e.g. controller.options.ki_x_per_kg=2
name: geometric_integral
options:
  ki_x_per_kg: 8.0       # 1/s^3: k_Ix = ki_x_per_kg m
  c1: 2.0                # 1/s
  ki_R: 1.0              # N m/(rad s)
  c2: 1.0                # 1/s
  max_force_per_kg: 5.0  # N/kg, anti-windup bound of the position term, per axis
  max_moment: 0.5        # N m, anti-windup bound of the attitude term, per axis
