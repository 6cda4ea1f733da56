# Plain geometric controller (Lee, Leok & McClamroch 2010): Delta_bar = 0.
name: geometric
# gains: the defaults of quadnn.params.GeometricGains (Lee 2010); override e.g. controller.gains.kx=20
