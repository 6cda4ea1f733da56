<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuadrotorWind" instantiationToken="{41be48f2-5451-5e87-8389-315df79e4b9b}"
  description="Quadrotor on SE(3) with a blade-element wind model (Bisheban and Lee), FMI 3.0"
  generationTool="quadnn fmu/variables.py" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="QuadrotorWind3" canGetAndSetFMUState="true" canSerializeFMUState="true"/>
  <CoSimulation modelIdentifier="QuadrotorWind3" canHandleVariableCommunicationStepSize="true" canGetAndSetFMUState="true" canSerializeFMUState="true" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="1/s"><BaseUnit s="-1"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/></Unit>
    <Unit name="1/rad"><BaseUnit rad="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad/s2"><BaseUnit s="-2" rad="1"/></Unit>
    <Unit name="rad.s/m"><BaseUnit m="-1" s="1" rad="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m/rad"><BaseUnit kg="1" m="2" s="-2" rad="-1"/></Unit>
    <Unit name="N.s2/rad2"><BaseUnit kg="1" m="1" rad="-2"/></Unit>
    <Unit name="kg/m"><BaseUnit kg="1" m="-1"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="errors"/>
    <Category name="logStatusWarning" description="warnings"/>
    <Category name="logCalls" description="every FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.002" tolerance="1e-10"/>
  <ModelVariables>
    <Float64 name="m" valueReference="0" causality="parameter" variability="tunable" description="vehicle mass [Lee, Leok &amp; McClamroch 2010]" unit="kg" min="0.0" start="4.34"/>
    <Float64 name="J" valueReference="1" causality="parameter" variability="tunable" description="inertia about b1, b2, b3 [Lee 2010]" unit="kg.m2" min="0.0" start="0.082 0.0845 0.1377"><Dimension start="3"/></Float64>
    <Float64 name="d_h" valueReference="2" causality="parameter" variability="fixed" description="horizontal rotor offset from the centre of mass [Lee 2010]" unit="m" min="0.0" start="0.315"/>
    <Float64 name="d_v" valueReference="3" causality="parameter" variability="fixed" description="b3 coordinate of the rotor discs, &lt; 0 above the CoM [Pounds X-4]" unit="m" min="-1.0" max="1.0" start="-0.007"/>
    <Float64 name="r_p" valueReference="4" causality="parameter" variability="fixed" description="rotor radius [Pounds X-4]" unit="m" min="0.0" start="0.165"/>
    <Float64 name="chord" valueReference="5" causality="parameter" variability="fixed" description="blade chord c [Pounds X-4]" unit="m" min="0.0" start="0.018"/>
    <Float64 name="N_b" valueReference="6" causality="parameter" variability="fixed" description="number of blades per rotor [Pounds X-4]" unit="1" min="1.0" max="12.0" start="2.0"/>
    <Float64 name="C_la" valueReference="7" causality="parameter" variability="fixed" description="blade lift-curve slope C_l_alpha [Pounds X-4]" unit="1/rad" min="0.0" start="5.5"/>
    <Float64 name="theta_0" valueReference="8" causality="parameter" variability="fixed" description="blade pitch at 75 % radius [Pounds X-4]" unit="rad" min="0.0" max="1.5707963267948966" start="0.153"/>
    <Float64 name="rho" valueReference="9" causality="parameter" variability="fixed" description="air density [Pounds]" unit="kg/m3" min="0.0" start="1.184"/>
    <Float64 name="C_D0" valueReference="10" causality="parameter" variability="fixed" description="blade profile drag coefficient (&gt;= 0) [typical]" unit="1" min="0.0" start="0.008"/>
    <Float64 name="C_alpha" valueReference="11" causality="parameter" variability="fixed" description="flapping-angle coefficient (&gt;= 0) [order of magnitude]" unit="rad.s/m" min="0.0" start="0.002"/>
    <Float64 name="K_beta" valueReference="12" causality="parameter" variability="fixed" description="hub stiffness of the blade (&gt;= 0) [order of magnitude]" unit="N.m/rad" min="0.0" start="0.25"/>
    <Float64 name="C_d" valueReference="13" causality="parameter" variability="tunable" description="body drag coefficient, N/(m/s)^2 (&gt;= 0) [order of magnitude]" unit="kg/m" min="0.0" start="0.1"/>
    <Float64 name="g" valueReference="14" causality="parameter" variability="fixed" description="gravitational acceleration" unit="m/s2" min="0.0" start="9.81"/>
    <Float64 name="dt_internal" valueReference="15" causality="parameter" variability="fixed" description="largest internal step of the Co-Simulation integrator" unit="s" min="0.0" max="1.0" start="0.001"/>
    <Float64 name="max_substeps" valueReference="16" causality="parameter" variability="fixed" description="most internal steps one fmi2DoStep may take (bounded work per call; beyond it the call fails naming the step)" unit="1" min="1.0" max="1000000000000.0" start="1000000.0"/>
    <Float64 name="tau_up" valueReference="17" causality="parameter" variability="tunable" description="motor time constant while speeding up (0: instant) [RotorPy, PX4 SIH]" unit="s" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="tau_down" valueReference="18" causality="parameter" variability="tunable" description="motor time constant while slowing down (0: instant) [RotorS Iris]" unit="s" min="0.0" max="10.0" start="0.0"/>
    <Float64 name="omega_dot_max" valueReference="19" causality="parameter" variability="tunable" description="slew-rate limit of the rotor speed (0: no limit)" unit="rad/s2" min="0.0" max="1000000000.0" start="0.0"/>
    <Float64 name="omega_min" valueReference="20" causality="parameter" variability="tunable" description="lowest rotor speed the ESC runs (commands below are raised to it)" unit="rad/s" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="omega_max" valueReference="21" causality="parameter" variability="tunable" description="highest rotor speed the ESC runs (commands above are cut to it) [the paper vehicle's motor limit]" unit="rad/s" min="0.0" max="10000.0" start="1400.0"/>
    <Float64 name="eta" valueReference="22" causality="parameter" variability="tunable" description="efficiency of rotors 1..4 on its thrust, torque and hub moment (1 nominal, 0 no load: a stopped or lost rotor)" unit="1" min="0.0" max="1.0" start="1.0 1.0 1.0 1.0"><Dimension start="4"/></Float64>
    <Float64 name="x0" valueReference="23" causality="parameter" variability="fixed" description="initial position (inertial)" unit="m" start="0.0 0.0 0.0"><Dimension start="3"/></Float64>
    <Float64 name="v0" valueReference="24" causality="parameter" variability="fixed" description="initial velocity (inertial)" unit="m/s" start="0.0 0.0 0.0"><Dimension start="3"/></Float64>
    <Float64 name="R0" valueReference="25" causality="parameter" variability="fixed" description="initial attitude (body to inertial)" unit="1" start="1.0 0.0 0.0 0.0 1.0 0.0 0.0 0.0 1.0"><Dimension start="3"/><Dimension start="3"/></Float64>
    <Float64 name="Omega0" valueReference="26" causality="parameter" variability="fixed" description="initial body angular velocity" unit="rad/s" start="0.0 0.0 0.0"><Dimension start="3"/></Float64>
    <Float64 name="omega" valueReference="27" causality="input" variability="continuous" description="commanded speed of rotors 1..4 (&gt;= 0; starts at hover for the default vehicle)" unit="rad/s" min="0.0" max="10000.0" nominal="1000.0" start="880.7605152935089 880.7605152935089 880.7605152935089 880.7605152935089"><Dimension start="4"/></Float64>
    <Float64 name="vw" valueReference="28" causality="input" variability="continuous" description="wind velocity at the centre of mass (inertial)" unit="m/s" min="-200.0" max="200.0" start="0.0 0.0 0.0"><Dimension start="3"/></Float64>
    <Float64 name="dvw" valueReference="29" causality="input" variability="continuous" description="wind at rotors 1..4's hub minus vw (inertial); 0: uniform wind" unit="m/s" min="-200.0" max="200.0" start="0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0 0.0"><Dimension start="4"/><Dimension start="3"/></Float64>
    <Float64 name="x" valueReference="30" causality="output" variability="continuous" initial="calculated" description="position of the centre of mass (inertial)" unit="m"><Dimension start="3"/></Float64>
    <Float64 name="v" valueReference="31" causality="output" variability="continuous" initial="calculated" description="velocity (inertial)" unit="m/s"><Dimension start="3"/></Float64>
    <Float64 name="R" valueReference="32" causality="output" variability="continuous" initial="calculated" description="attitude (body to inertial)" unit="1"><Dimension start="3"/><Dimension start="3"/></Float64>
    <Float64 name="Omega" valueReference="33" causality="output" variability="continuous" initial="calculated" description="body angular velocity" unit="rad/s"><Dimension start="3"/></Float64>
    <Float64 name="omega_r" valueReference="34" causality="output" variability="continuous" initial="calculated" description="speed of rotors 1..4 (starts at its clipped command)" unit="rad/s"><Dimension start="4"/></Float64>
    <Float64 name="der(x)" valueReference="35" causality="local" variability="continuous" initial="calculated" description="time derivative of x_1" unit="m/s" derivative="30"><Dimension start="3"/></Float64>
    <Float64 name="der(v)" valueReference="36" causality="local" variability="continuous" initial="calculated" description="time derivative of v_1" unit="m/s2" derivative="31"><Dimension start="3"/></Float64>
    <Float64 name="der(R)" valueReference="37" causality="local" variability="continuous" initial="calculated" description="time derivative of R_11" unit="1/s" derivative="32"><Dimension start="3"/><Dimension start="3"/></Float64>
    <Float64 name="der(Omega)" valueReference="38" causality="local" variability="continuous" initial="calculated" description="time derivative of Omega_1" unit="rad/s2" derivative="33"><Dimension start="3"/></Float64>
    <Float64 name="der(omega_r)" valueReference="39" causality="local" variability="continuous" initial="calculated" description="time derivative of omega_r_1" unit="rad/s2" derivative="34"><Dimension start="4"/></Float64>
    <Float64 name="T" valueReference="40" causality="output" variability="continuous" initial="calculated" description="thrust of rotors 1..4" unit="N"><Dimension start="4"/></Float64>
    <Float64 name="Q" valueReference="41" causality="output" variability="continuous" initial="calculated" description="reaction torque of rotors 1..4" unit="N.m"><Dimension start="4"/></Float64>
    <Float64 name="C_T" valueReference="42" causality="output" variability="continuous" initial="calculated" description="thrust coefficient of rotors 1..4" unit="1"><Dimension start="4"/></Float64>
    <Float64 name="lambda" valueReference="43" causality="output" variability="continuous" initial="calculated" description="induced inflow ratio of rotors 1..4" unit="1"><Dimension start="4"/></Float64>
    <Float64 name="alpha" valueReference="44" causality="output" variability="continuous" initial="calculated" description="blade flapping angle of rotors 1..4" unit="rad"><Dimension start="4"/></Float64>
    <Float64 name="F" valueReference="45" causality="output" variability="continuous" initial="calculated" description="total external force U_e (inertial)" unit="N"><Dimension start="3"/></Float64>
    <Float64 name="M" valueReference="46" causality="output" variability="continuous" initial="calculated" description="total external moment M_e (body)" unit="N.m"><Dimension start="3"/></Float64>
    <Float64 name="Delta1" valueReference="47" causality="output" variability="continuous" initial="calculated" description="true disturbance U'_e - U_e (inertial)" unit="N"><Dimension start="3"/></Float64>
    <Float64 name="Delta2" valueReference="48" causality="output" variability="continuous" initial="calculated" description="true disturbance M'_e - M_e (body)" unit="N.m"><Dimension start="3"/></Float64>
    <Float64 name="inflow_residual" valueReference="49" causality="output" variability="continuous" initial="calculated" description="largest scaled residual of the inflow solve" unit="1"/>
    <Float64 name="C_T_prime" valueReference="50" causality="calculatedParameter" variability="fixed" initial="calculated" description="controller thrust constant C'_T from the hover closed form" unit="N.s2/rad2"/>
    <Float64 name="C_TQ" valueReference="51" causality="calculatedParameter" variability="fixed" initial="calculated" description="controller torque-to-thrust ratio from the hover closed form" unit="m"/>
    <Float64 name="omega_hover" valueReference="52" causality="calculatedParameter" variability="fixed" initial="calculated" description="rotor speed for hover in still air, m g = 4 C'_T w^2; computed from the parameters on every parameter change (readable from instantiation on, for the defaults the inputs' start value)" unit="rad/s"/>
    <Float64 name="time" valueReference="53" causality="independent" variability="continuous" description="simulation time" unit="s"/>
    <Int32 name="inflow_failures" valueReference="54" causality="output" variability="discrete" initial="calculated" description="inflow solves that hit the iteration cap so far"/>
    <Boolean name="aero" valueReference="55" causality="parameter" variability="fixed" description="blade-element wind model on; off: the plant equals the controller model" start="true"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="30" dependencies="30"/>
    <Output valueReference="31" dependencies="31"/>
    <Output valueReference="32" dependencies="32"/>
    <Output valueReference="33" dependencies="33"/>
    <Output valueReference="34" dependencies="34"/>
    <Output valueReference="40" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="41" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="42" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="43" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="44" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="45" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="46" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="47" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="48" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="49" dependencies="27 28 29 31 32 33 34"/>
    <Output valueReference="54" dependencies=""/>
    <ContinuousStateDerivative valueReference="35" dependencies="31"/>
    <ContinuousStateDerivative valueReference="36" dependencies="27 28 29 31 32 33 34"/>
    <ContinuousStateDerivative valueReference="37" dependencies="32 33"/>
    <ContinuousStateDerivative valueReference="38" dependencies="27 28 29 31 32 33 34"/>
    <ContinuousStateDerivative valueReference="39" dependencies="27 34"/>
    <InitialUnknown valueReference="30" dependencies="23"/>
    <InitialUnknown valueReference="31" dependencies="24"/>
    <InitialUnknown valueReference="32" dependencies="25"/>
    <InitialUnknown valueReference="33" dependencies="26"/>
    <InitialUnknown valueReference="34" dependencies="20 21 27"/>
    <InitialUnknown valueReference="35" dependencies="24"/>
    <InitialUnknown valueReference="36" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="37" dependencies="25 26"/>
    <InitialUnknown valueReference="38" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="39" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 27 55"/>
    <InitialUnknown valueReference="40" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="41" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="42" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="43" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="44" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="45" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="46" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="47" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="48" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="49" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22 24 25 26 27 28 29 55"/>
    <InitialUnknown valueReference="50" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22"/>
    <InitialUnknown valueReference="51" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22"/>
    <InitialUnknown valueReference="52" dependencies="0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 17 18 19 20 21 22"/>
    <InitialUnknown valueReference="54" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
