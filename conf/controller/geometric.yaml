# Plain geometric controller (Lee, Leok & McClamroch 2010): Delta_bar = 0.
name: geometric
gains: {kx: 16.0, kv: 5.6, kR: 8.81, kOmega: 2.54}
