<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="QuadrotorWind"
  guid="{41be48f2-5451-5e87-8389-315df79e4b9b}"
  description="Quadrotor on SE(3) with a blade-element wind model (Bisheban and Lee)"
  generationTool="quadnn fmu/variables.py"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="QuadrotorWind" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true">
    <SourceFiles>
      <File name="fmi2.c"/>
      <File name="quadrotor.c"/>
      <File name="lanes.c"/>
    </SourceFiles>
  </ModelExchange>
  <CoSimulation modelIdentifier="QuadrotorWind" canHandleVariableCommunicationStepSize="true" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true">
    <SourceFiles>
      <File name="fmi2.c"/>
      <File name="quadrotor.c"/>
      <File name="lanes.c"/>
    </SourceFiles>
  </CoSimulation>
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
    <!-- 1 --><ScalarVariable name="m" valueReference="0" description="vehicle mass [Lee, Leok &amp; McClamroch 2010]" causality="parameter" variability="tunable" initial="exact"><Real unit="kg" start="4.34" min="0.0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="J_11" valueReference="1" description="inertia about b1 [Lee 2010]" causality="parameter" variability="tunable" initial="exact"><Real unit="kg.m2" start="0.082" min="0.0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="J_22" valueReference="2" description="inertia about b2 [Lee 2010]" causality="parameter" variability="tunable" initial="exact"><Real unit="kg.m2" start="0.0845" min="0.0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="J_33" valueReference="3" description="inertia about b3 [Lee 2010]" causality="parameter" variability="tunable" initial="exact"><Real unit="kg.m2" start="0.1377" min="0.0"/></ScalarVariable>
    <!-- 5 --><ScalarVariable name="d_h" valueReference="4" description="horizontal rotor offset from the centre of mass [Lee 2010]" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.315" min="0.0"/></ScalarVariable>
    <!-- 6 --><ScalarVariable name="d_v" valueReference="5" description="b3 coordinate of the rotor discs, &lt; 0 above the CoM [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="-0.007" min="-1.0" max="1.0"/></ScalarVariable>
    <!-- 7 --><ScalarVariable name="r_p" valueReference="6" description="rotor radius [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.165" min="0.0"/></ScalarVariable>
    <!-- 8 --><ScalarVariable name="chord" valueReference="7" description="blade chord c [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.018" min="0.0"/></ScalarVariable>
    <!-- 9 --><ScalarVariable name="N_b" valueReference="8" description="number of blades per rotor [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="2.0" min="1.0" max="12.0"/></ScalarVariable>
    <!-- 10 --><ScalarVariable name="C_la" valueReference="9" description="blade lift-curve slope C_l_alpha [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="1/rad" start="5.5" min="0.0"/></ScalarVariable>
    <!-- 11 --><ScalarVariable name="theta_0" valueReference="10" description="blade pitch at 75 % radius [Pounds X-4]" causality="parameter" variability="fixed" initial="exact"><Real unit="rad" start="0.153" min="0.0" max="1.5707963267948966"/></ScalarVariable>
    <!-- 12 --><ScalarVariable name="rho" valueReference="11" description="air density [Pounds]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg/m3" start="1.184" min="0.0"/></ScalarVariable>
    <!-- 13 --><ScalarVariable name="C_D0" valueReference="12" description="blade profile drag coefficient (&gt;= 0) [typical]" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.008" min="0.0"/></ScalarVariable>
    <!-- 14 --><ScalarVariable name="C_alpha" valueReference="13" description="flapping-angle coefficient (&gt;= 0) [order of magnitude]" causality="parameter" variability="fixed" initial="exact"><Real unit="rad.s/m" start="0.002" min="0.0"/></ScalarVariable>
    <!-- 15 --><ScalarVariable name="K_beta" valueReference="14" description="hub stiffness of the blade (&gt;= 0) [order of magnitude]" causality="parameter" variability="fixed" initial="exact"><Real unit="N.m/rad" start="0.25" min="0.0"/></ScalarVariable>
    <!-- 16 --><ScalarVariable name="C_d" valueReference="15" description="body drag coefficient, N/(m/s)^2 (&gt;= 0) [order of magnitude]" causality="parameter" variability="tunable" initial="exact"><Real unit="kg/m" start="0.1" min="0.0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="g" valueReference="16" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s2" start="9.81" min="0.0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="dt_internal" valueReference="17" description="largest internal step of the Co-Simulation integrator" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0.001" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="max_substeps" valueReference="18" description="most internal steps one fmi2DoStep may take (bounded work per call; beyond it the call fails naming the step)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1000000.0" min="1.0" max="1000000000000.0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="tau_up" valueReference="19" description="motor time constant while speeding up (0: instant) [RotorPy, PX4 SIH]" causality="parameter" variability="tunable" initial="exact"><Real unit="s" start="0.0" min="0.0" max="10.0"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="tau_down" valueReference="20" description="motor time constant while slowing down (0: instant) [RotorS Iris]" causality="parameter" variability="tunable" initial="exact"><Real unit="s" start="0.0" min="0.0" max="10.0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="omega_dot_max" valueReference="21" description="slew-rate limit of the rotor speed (0: no limit)" causality="parameter" variability="tunable" initial="exact"><Real unit="rad/s2" start="0.0" min="0.0" max="1000000000.0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="omega_min" valueReference="22" description="lowest rotor speed the ESC runs (commands below are raised to it)" causality="parameter" variability="tunable" initial="exact"><Real unit="rad/s" start="0.0" min="0.0" max="10000.0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="omega_max" valueReference="23" description="highest rotor speed the ESC runs (commands above are cut to it) [the paper vehicle's motor limit]" causality="parameter" variability="tunable" initial="exact"><Real unit="rad/s" start="1400.0" min="0.0" max="10000.0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="eta_1" valueReference="24" description="efficiency of rotor 1 on its thrust, torque and hub moment (1 nominal, 0 no load: a stopped or lost rotor)" causality="parameter" variability="tunable" initial="exact"><Real unit="1" start="1.0" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="eta_2" valueReference="25" description="efficiency of rotor 2 on its thrust, torque and hub moment (1 nominal, 0 no load: a stopped or lost rotor)" causality="parameter" variability="tunable" initial="exact"><Real unit="1" start="1.0" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="eta_3" valueReference="26" description="efficiency of rotor 3 on its thrust, torque and hub moment (1 nominal, 0 no load: a stopped or lost rotor)" causality="parameter" variability="tunable" initial="exact"><Real unit="1" start="1.0" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="eta_4" valueReference="27" description="efficiency of rotor 4 on its thrust, torque and hub moment (1 nominal, 0 no load: a stopped or lost rotor)" causality="parameter" variability="tunable" initial="exact"><Real unit="1" start="1.0" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="x0_1" valueReference="28" description="initial position (inertial), component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="x0_2" valueReference="29" description="initial position (inertial), component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="x0_3" valueReference="30" description="initial position (inertial), component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="v0_1" valueReference="31" description="initial velocity (inertial), component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="v0_2" valueReference="32" description="initial velocity (inertial), component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="v0_3" valueReference="33" description="initial velocity (inertial), component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="R0_11" valueReference="34" description="initial attitude, entry 11 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="R0_12" valueReference="35" description="initial attitude, entry 12 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="R0_13" valueReference="36" description="initial attitude, entry 13 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="R0_21" valueReference="37" description="initial attitude, entry 21 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="R0_22" valueReference="38" description="initial attitude, entry 22 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="R0_23" valueReference="39" description="initial attitude, entry 23 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="R0_31" valueReference="40" description="initial attitude, entry 31 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="R0_32" valueReference="41" description="initial attitude, entry 32 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="R0_33" valueReference="42" description="initial attitude, entry 33 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="Omega0_1" valueReference="43" description="initial body angular velocity, component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="Omega0_2" valueReference="44" description="initial body angular velocity, component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="Omega0_3" valueReference="45" description="initial body angular velocity, component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="omega_1" valueReference="46" description="commanded speed of rotor 1 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="omega_2" valueReference="47" description="commanded speed of rotor 2 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="omega_3" valueReference="48" description="commanded speed of rotor 3 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="omega_4" valueReference="49" description="commanded speed of rotor 4 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="vw_1" valueReference="50" description="wind velocity at the centre of mass (inertial), component 1" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="vw_2" valueReference="51" description="wind velocity at the centre of mass (inertial), component 2" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="vw_3" valueReference="52" description="wind velocity at the centre of mass (inertial), component 3" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="dvw_11" valueReference="53" description="wind at rotor 1's hub minus vw (inertial), component 1; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="dvw_12" valueReference="54" description="wind at rotor 1's hub minus vw (inertial), component 2; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="dvw_13" valueReference="55" description="wind at rotor 1's hub minus vw (inertial), component 3; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="dvw_21" valueReference="56" description="wind at rotor 2's hub minus vw (inertial), component 1; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="dvw_22" valueReference="57" description="wind at rotor 2's hub minus vw (inertial), component 2; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="dvw_23" valueReference="58" description="wind at rotor 2's hub minus vw (inertial), component 3; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="dvw_31" valueReference="59" description="wind at rotor 3's hub minus vw (inertial), component 1; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="dvw_32" valueReference="60" description="wind at rotor 3's hub minus vw (inertial), component 2; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="dvw_33" valueReference="61" description="wind at rotor 3's hub minus vw (inertial), component 3; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="dvw_41" valueReference="62" description="wind at rotor 4's hub minus vw (inertial), component 1; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="dvw_42" valueReference="63" description="wind at rotor 4's hub minus vw (inertial), component 2; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="dvw_43" valueReference="64" description="wind at rotor 4's hub minus vw (inertial), component 3; 0: uniform wind" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="x_1" valueReference="65" description="position of the centre of mass (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="x_2" valueReference="66" description="position of the centre of mass (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="x_3" valueReference="67" description="position of the centre of mass (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="v_1" valueReference="68" description="velocity (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="v_2" valueReference="69" description="velocity (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="v_3" valueReference="70" description="velocity (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="R_11" valueReference="71" description="attitude, entry 11 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="R_12" valueReference="72" description="attitude, entry 12 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="R_13" valueReference="73" description="attitude, entry 13 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="R_21" valueReference="74" description="attitude, entry 21 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="R_22" valueReference="75" description="attitude, entry 22 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="R_23" valueReference="76" description="attitude, entry 23 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="R_31" valueReference="77" description="attitude, entry 31 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="R_32" valueReference="78" description="attitude, entry 32 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="R_33" valueReference="79" description="attitude, entry 33 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="Omega_1" valueReference="80" description="body angular velocity, component 1" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="Omega_2" valueReference="81" description="body angular velocity, component 2" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="Omega_3" valueReference="82" description="body angular velocity, component 3" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="omega_r_1" valueReference="83" description="speed of rotor 1 (starts at its clipped command)" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="omega_r_2" valueReference="84" description="speed of rotor 2 (starts at its clipped command)" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="omega_r_3" valueReference="85" description="speed of rotor 3 (starts at its clipped command)" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="omega_r_4" valueReference="86" description="speed of rotor 4 (starts at its clipped command)" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="der(x_1)" valueReference="87" description="time derivative of x_1" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="66"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="der(x_2)" valueReference="88" description="time derivative of x_2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="67"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="der(x_3)" valueReference="89" description="time derivative of x_3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="68"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="der(v_1)" valueReference="90" description="time derivative of v_1" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="69"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="der(v_2)" valueReference="91" description="time derivative of v_2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="70"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="der(v_3)" valueReference="92" description="time derivative of v_3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="71"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="der(R_11)" valueReference="93" description="time derivative of R_11" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="72"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="der(R_12)" valueReference="94" description="time derivative of R_12" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="73"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="der(R_13)" valueReference="95" description="time derivative of R_13" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="74"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="der(R_21)" valueReference="96" description="time derivative of R_21" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="75"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="der(R_22)" valueReference="97" description="time derivative of R_22" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="76"/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="der(R_23)" valueReference="98" description="time derivative of R_23" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="77"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="der(R_31)" valueReference="99" description="time derivative of R_31" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="78"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="der(R_32)" valueReference="100" description="time derivative of R_32" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="79"/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="der(R_33)" valueReference="101" description="time derivative of R_33" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="80"/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="der(Omega_1)" valueReference="102" description="time derivative of Omega_1" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="81"/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="der(Omega_2)" valueReference="103" description="time derivative of Omega_2" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="82"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="der(Omega_3)" valueReference="104" description="time derivative of Omega_3" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="83"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="der(omega_r_1)" valueReference="105" description="time derivative of omega_r_1" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="84"/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="der(omega_r_2)" valueReference="106" description="time derivative of omega_r_2" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="85"/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="der(omega_r_3)" valueReference="107" description="time derivative of omega_r_3" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="86"/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="der(omega_r_4)" valueReference="108" description="time derivative of omega_r_4" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="87"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="T_1" valueReference="109" description="thrust of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="T_2" valueReference="110" description="thrust of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="T_3" valueReference="111" description="thrust of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="T_4" valueReference="112" description="thrust of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="Q_1" valueReference="113" description="reaction torque of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="Q_2" valueReference="114" description="reaction torque of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="Q_3" valueReference="115" description="reaction torque of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="Q_4" valueReference="116" description="reaction torque of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="C_T_1" valueReference="117" description="thrust coefficient of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 119 --><ScalarVariable name="C_T_2" valueReference="118" description="thrust coefficient of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 120 --><ScalarVariable name="C_T_3" valueReference="119" description="thrust coefficient of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 121 --><ScalarVariable name="C_T_4" valueReference="120" description="thrust coefficient of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 122 --><ScalarVariable name="lambda_1" valueReference="121" description="induced inflow ratio of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 123 --><ScalarVariable name="lambda_2" valueReference="122" description="induced inflow ratio of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 124 --><ScalarVariable name="lambda_3" valueReference="123" description="induced inflow ratio of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 125 --><ScalarVariable name="lambda_4" valueReference="124" description="induced inflow ratio of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 126 --><ScalarVariable name="alpha_1" valueReference="125" description="blade flapping angle of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 127 --><ScalarVariable name="alpha_2" valueReference="126" description="blade flapping angle of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 128 --><ScalarVariable name="alpha_3" valueReference="127" description="blade flapping angle of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 129 --><ScalarVariable name="alpha_4" valueReference="128" description="blade flapping angle of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 130 --><ScalarVariable name="F_1" valueReference="129" description="total external force U_e (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 131 --><ScalarVariable name="F_2" valueReference="130" description="total external force U_e (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 132 --><ScalarVariable name="F_3" valueReference="131" description="total external force U_e (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 133 --><ScalarVariable name="M_1" valueReference="132" description="total external moment M_e (body), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 134 --><ScalarVariable name="M_2" valueReference="133" description="total external moment M_e (body), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 135 --><ScalarVariable name="M_3" valueReference="134" description="total external moment M_e (body), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 136 --><ScalarVariable name="Delta1_1" valueReference="135" description="true disturbance U'_e - U_e (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 137 --><ScalarVariable name="Delta1_2" valueReference="136" description="true disturbance U'_e - U_e (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 138 --><ScalarVariable name="Delta1_3" valueReference="137" description="true disturbance U'_e - U_e (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 139 --><ScalarVariable name="Delta2_1" valueReference="138" description="true disturbance M'_e - M_e (body), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 140 --><ScalarVariable name="Delta2_2" valueReference="139" description="true disturbance M'_e - M_e (body), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 141 --><ScalarVariable name="Delta2_3" valueReference="140" description="true disturbance M'_e - M_e (body), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 142 --><ScalarVariable name="inflow_residual" valueReference="141" description="largest scaled residual of the inflow solve" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 143 --><ScalarVariable name="C_T_prime" valueReference="142" description="controller thrust constant C'_T from the hover closed form" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="N.s2/rad2"/></ScalarVariable>
    <!-- 144 --><ScalarVariable name="C_TQ" valueReference="143" description="controller torque-to-thrust ratio from the hover closed form" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 145 --><ScalarVariable name="omega_hover" valueReference="144" description="rotor speed for hover in still air, m g = 4 C'_T w^2; computed from the parameters on every parameter change (readable from instantiation on, for the defaults the inputs' start value)" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 146 --><ScalarVariable name="inflow_failures" valueReference="0" description="inflow solves that hit the iteration cap so far" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 147 --><ScalarVariable name="aero" valueReference="0" description="blade-element wind model on; off: the plant equals the controller model" causality="parameter" variability="fixed" initial="exact"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="66" dependencies="66"/>
      <Unknown index="67" dependencies="67"/>
      <Unknown index="68" dependencies="68"/>
      <Unknown index="69" dependencies="69"/>
      <Unknown index="70" dependencies="70"/>
      <Unknown index="71" dependencies="71"/>
      <Unknown index="72" dependencies="72"/>
      <Unknown index="73" dependencies="73"/>
      <Unknown index="74" dependencies="74"/>
      <Unknown index="75" dependencies="75"/>
      <Unknown index="76" dependencies="76"/>
      <Unknown index="77" dependencies="77"/>
      <Unknown index="78" dependencies="78"/>
      <Unknown index="79" dependencies="79"/>
      <Unknown index="80" dependencies="80"/>
      <Unknown index="81" dependencies="81"/>
      <Unknown index="82" dependencies="82"/>
      <Unknown index="83" dependencies="83"/>
      <Unknown index="84" dependencies="84"/>
      <Unknown index="85" dependencies="85"/>
      <Unknown index="86" dependencies="86"/>
      <Unknown index="87" dependencies="87"/>
      <Unknown index="110" dependencies="47 51 52 53 54 55 56 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84"/>
      <Unknown index="111" dependencies="48 51 52 53 57 58 59 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 85"/>
      <Unknown index="112" dependencies="49 51 52 53 60 61 62 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 86"/>
      <Unknown index="113" dependencies="50 51 52 53 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 87"/>
      <Unknown index="114" dependencies="47 51 52 53 54 55 56 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84"/>
      <Unknown index="115" dependencies="48 51 52 53 57 58 59 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 85"/>
      <Unknown index="116" dependencies="49 51 52 53 60 61 62 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 86"/>
      <Unknown index="117" dependencies="50 51 52 53 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 87"/>
      <Unknown index="118" dependencies="47 51 52 53 54 55 56 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84"/>
      <Unknown index="119" dependencies="48 51 52 53 57 58 59 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 85"/>
      <Unknown index="120" dependencies="49 51 52 53 60 61 62 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 86"/>
      <Unknown index="121" dependencies="50 51 52 53 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 87"/>
      <Unknown index="122" dependencies="47 51 52 53 54 55 56 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84"/>
      <Unknown index="123" dependencies="48 51 52 53 57 58 59 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 85"/>
      <Unknown index="124" dependencies="49 51 52 53 60 61 62 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 86"/>
      <Unknown index="125" dependencies="50 51 52 53 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 87"/>
      <Unknown index="126" dependencies="47 51 52 53 54 55 56 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84"/>
      <Unknown index="127" dependencies="48 51 52 53 57 58 59 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 85"/>
      <Unknown index="128" dependencies="49 51 52 53 60 61 62 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 86"/>
      <Unknown index="129" dependencies="50 51 52 53 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 87"/>
      <Unknown index="130" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="131" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="132" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="133" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="134" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="135" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="136" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="137" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="138" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="139" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="140" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="141" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="142" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="146" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="88" dependencies="69"/>
      <Unknown index="89" dependencies="70"/>
      <Unknown index="90" dependencies="71"/>
      <Unknown index="91" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="92" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="93" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="94" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="95" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="96" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="97" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="98" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="99" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="100" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="101" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="102" dependencies="72 73 74 75 76 77 78 79 80 81 82 83"/>
      <Unknown index="103" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="104" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="105" dependencies="47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87"/>
      <Unknown index="106" dependencies="47 84"/>
      <Unknown index="107" dependencies="48 85"/>
      <Unknown index="108" dependencies="49 86"/>
      <Unknown index="109" dependencies="50 87"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="66" dependencies="29"/>
      <Unknown index="67" dependencies="30"/>
      <Unknown index="68" dependencies="31"/>
      <Unknown index="69" dependencies="32"/>
      <Unknown index="70" dependencies="33"/>
      <Unknown index="71" dependencies="34"/>
      <Unknown index="72" dependencies="35"/>
      <Unknown index="73" dependencies="36"/>
      <Unknown index="74" dependencies="37"/>
      <Unknown index="75" dependencies="38"/>
      <Unknown index="76" dependencies="39"/>
      <Unknown index="77" dependencies="40"/>
      <Unknown index="78" dependencies="41"/>
      <Unknown index="79" dependencies="42"/>
      <Unknown index="80" dependencies="43"/>
      <Unknown index="81" dependencies="44"/>
      <Unknown index="82" dependencies="45"/>
      <Unknown index="83" dependencies="46"/>
      <Unknown index="84" dependencies="23 24 47"/>
      <Unknown index="85" dependencies="23 24 48"/>
      <Unknown index="86" dependencies="23 24 49"/>
      <Unknown index="87" dependencies="23 24 50"/>
      <Unknown index="88" dependencies="32"/>
      <Unknown index="89" dependencies="33"/>
      <Unknown index="90" dependencies="34"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="94" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="95" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="96" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="97" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="98" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="99" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="100" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="101" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="102" dependencies="35 36 37 38 39 40 41 42 43 44 45 46"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 47 147"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 48 147"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 49 147"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 50 147"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 51 52 53 54 55 56 147"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 48 51 52 53 57 58 59 147"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 49 51 52 53 60 61 62 147"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 50 51 52 53 63 64 65 147"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 51 52 53 54 55 56 147"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 48 51 52 53 57 58 59 147"/>
      <Unknown index="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 49 51 52 53 60 61 62 147"/>
      <Unknown index="117" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 50 51 52 53 63 64 65 147"/>
      <Unknown index="118" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 51 52 53 54 55 56 147"/>
      <Unknown index="119" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 48 51 52 53 57 58 59 147"/>
      <Unknown index="120" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 49 51 52 53 60 61 62 147"/>
      <Unknown index="121" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 50 51 52 53 63 64 65 147"/>
      <Unknown index="122" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 51 52 53 54 55 56 147"/>
      <Unknown index="123" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 48 51 52 53 57 58 59 147"/>
      <Unknown index="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 49 51 52 53 60 61 62 147"/>
      <Unknown index="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 50 51 52 53 63 64 65 147"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 51 52 53 54 55 56 147"/>
      <Unknown index="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 48 51 52 53 57 58 59 147"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 49 51 52 53 60 61 62 147"/>
      <Unknown index="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 50 51 52 53 63 64 65 147"/>
      <Unknown index="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="131" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="133" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="134" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="135" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="136" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="137" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="138" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="141" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 147"/>
      <Unknown index="143" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="144" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="145" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 20 21 22 23 24 25 26 27 28"/>
      <Unknown index="146" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
