<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="QuadrotorWind"
  guid="{01744d57-84df-5751-bd45-ae605249870b}"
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
    <!-- 1 --><ScalarVariable name="m" valueReference="0" description="vehicle mass [Lee, Leok &amp; McClamroch 2010]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg" start="4.34" min="0.0"/></ScalarVariable>
    <!-- 2 --><ScalarVariable name="J_11" valueReference="1" description="inertia about b1 [Lee 2010]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg.m2" start="0.082" min="0.0"/></ScalarVariable>
    <!-- 3 --><ScalarVariable name="J_22" valueReference="2" description="inertia about b2 [Lee 2010]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg.m2" start="0.0845" min="0.0"/></ScalarVariable>
    <!-- 4 --><ScalarVariable name="J_33" valueReference="3" description="inertia about b3 [Lee 2010]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg.m2" start="0.1377" min="0.0"/></ScalarVariable>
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
    <!-- 16 --><ScalarVariable name="C_d" valueReference="15" description="body drag coefficient, N/(m/s)^2 (&gt;= 0) [order of magnitude]" causality="parameter" variability="fixed" initial="exact"><Real unit="kg/m" start="0.1" min="0.0"/></ScalarVariable>
    <!-- 17 --><ScalarVariable name="g" valueReference="16" description="gravitational acceleration" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s2" start="9.81" min="0.0"/></ScalarVariable>
    <!-- 18 --><ScalarVariable name="dt_internal" valueReference="17" description="largest internal step of the Co-Simulation integrator" causality="parameter" variability="fixed" initial="exact"><Real unit="s" start="0.001" min="0.0" max="1.0"/></ScalarVariable>
    <!-- 19 --><ScalarVariable name="max_substeps" valueReference="18" description="most internal steps one fmi2DoStep may take (bounded work per call; beyond it the call fails naming the step)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1000000.0" min="1.0" max="1000000000000.0"/></ScalarVariable>
    <!-- 20 --><ScalarVariable name="x0_1" valueReference="19" description="initial position (inertial), component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 21 --><ScalarVariable name="x0_2" valueReference="20" description="initial position (inertial), component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 22 --><ScalarVariable name="x0_3" valueReference="21" description="initial position (inertial), component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="m" start="0.0"/></ScalarVariable>
    <!-- 23 --><ScalarVariable name="v0_1" valueReference="22" description="initial velocity (inertial), component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 24 --><ScalarVariable name="v0_2" valueReference="23" description="initial velocity (inertial), component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 25 --><ScalarVariable name="v0_3" valueReference="24" description="initial velocity (inertial), component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="m/s" start="0.0"/></ScalarVariable>
    <!-- 26 --><ScalarVariable name="R0_11" valueReference="25" description="initial attitude, entry 11 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 27 --><ScalarVariable name="R0_12" valueReference="26" description="initial attitude, entry 12 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 28 --><ScalarVariable name="R0_13" valueReference="27" description="initial attitude, entry 13 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 29 --><ScalarVariable name="R0_21" valueReference="28" description="initial attitude, entry 21 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 30 --><ScalarVariable name="R0_22" valueReference="29" description="initial attitude, entry 22 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 31 --><ScalarVariable name="R0_23" valueReference="30" description="initial attitude, entry 23 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 32 --><ScalarVariable name="R0_31" valueReference="31" description="initial attitude, entry 31 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 33 --><ScalarVariable name="R0_32" valueReference="32" description="initial attitude, entry 32 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="0.0"/></ScalarVariable>
    <!-- 34 --><ScalarVariable name="R0_33" valueReference="33" description="initial attitude, entry 33 (body to inertial)" causality="parameter" variability="fixed" initial="exact"><Real unit="1" start="1.0"/></ScalarVariable>
    <!-- 35 --><ScalarVariable name="Omega0_1" valueReference="34" description="initial body angular velocity, component 1" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 36 --><ScalarVariable name="Omega0_2" valueReference="35" description="initial body angular velocity, component 2" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 37 --><ScalarVariable name="Omega0_3" valueReference="36" description="initial body angular velocity, component 3" causality="parameter" variability="fixed" initial="exact"><Real unit="rad/s" start="0.0"/></ScalarVariable>
    <!-- 38 --><ScalarVariable name="omega_1" valueReference="37" description="speed of rotor 1 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 39 --><ScalarVariable name="omega_2" valueReference="38" description="speed of rotor 2 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 40 --><ScalarVariable name="omega_3" valueReference="39" description="speed of rotor 3 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 41 --><ScalarVariable name="omega_4" valueReference="40" description="speed of rotor 4 (&gt;= 0; starts at hover for the default vehicle)" causality="input" variability="continuous"><Real unit="rad/s" start="880.7605152935089" min="0.0" max="10000.0" nominal="1000.0"/></ScalarVariable>
    <!-- 42 --><ScalarVariable name="vw_1" valueReference="41" description="wind velocity (inertial), component 1" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 43 --><ScalarVariable name="vw_2" valueReference="42" description="wind velocity (inertial), component 2" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 44 --><ScalarVariable name="vw_3" valueReference="43" description="wind velocity (inertial), component 3" causality="input" variability="continuous"><Real unit="m/s" start="0.0" min="-200.0" max="200.0"/></ScalarVariable>
    <!-- 45 --><ScalarVariable name="x_1" valueReference="44" description="position of the centre of mass (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 46 --><ScalarVariable name="x_2" valueReference="45" description="position of the centre of mass (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 47 --><ScalarVariable name="x_3" valueReference="46" description="position of the centre of mass (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 48 --><ScalarVariable name="v_1" valueReference="47" description="velocity (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 49 --><ScalarVariable name="v_2" valueReference="48" description="velocity (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 50 --><ScalarVariable name="v_3" valueReference="49" description="velocity (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="m/s"/></ScalarVariable>
    <!-- 51 --><ScalarVariable name="R_11" valueReference="50" description="attitude, entry 11 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 52 --><ScalarVariable name="R_12" valueReference="51" description="attitude, entry 12 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 53 --><ScalarVariable name="R_13" valueReference="52" description="attitude, entry 13 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 54 --><ScalarVariable name="R_21" valueReference="53" description="attitude, entry 21 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 55 --><ScalarVariable name="R_22" valueReference="54" description="attitude, entry 22 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 56 --><ScalarVariable name="R_23" valueReference="55" description="attitude, entry 23 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 57 --><ScalarVariable name="R_31" valueReference="56" description="attitude, entry 31 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 58 --><ScalarVariable name="R_32" valueReference="57" description="attitude, entry 32 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 59 --><ScalarVariable name="R_33" valueReference="58" description="attitude, entry 33 (body to inertial)" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 60 --><ScalarVariable name="Omega_1" valueReference="59" description="body angular velocity, component 1" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 61 --><ScalarVariable name="Omega_2" valueReference="60" description="body angular velocity, component 2" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 62 --><ScalarVariable name="Omega_3" valueReference="61" description="body angular velocity, component 3" causality="output" variability="continuous" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 63 --><ScalarVariable name="der(x_1)" valueReference="62" description="time derivative of x_1" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="45"/></ScalarVariable>
    <!-- 64 --><ScalarVariable name="der(x_2)" valueReference="63" description="time derivative of x_2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="46"/></ScalarVariable>
    <!-- 65 --><ScalarVariable name="der(x_3)" valueReference="64" description="time derivative of x_3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s" derivative="47"/></ScalarVariable>
    <!-- 66 --><ScalarVariable name="der(v_1)" valueReference="65" description="time derivative of v_1" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="48"/></ScalarVariable>
    <!-- 67 --><ScalarVariable name="der(v_2)" valueReference="66" description="time derivative of v_2" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="49"/></ScalarVariable>
    <!-- 68 --><ScalarVariable name="der(v_3)" valueReference="67" description="time derivative of v_3" causality="local" variability="continuous" initial="calculated"><Real unit="m/s2" derivative="50"/></ScalarVariable>
    <!-- 69 --><ScalarVariable name="der(R_11)" valueReference="68" description="time derivative of R_11" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="51"/></ScalarVariable>
    <!-- 70 --><ScalarVariable name="der(R_12)" valueReference="69" description="time derivative of R_12" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="52"/></ScalarVariable>
    <!-- 71 --><ScalarVariable name="der(R_13)" valueReference="70" description="time derivative of R_13" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="53"/></ScalarVariable>
    <!-- 72 --><ScalarVariable name="der(R_21)" valueReference="71" description="time derivative of R_21" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="54"/></ScalarVariable>
    <!-- 73 --><ScalarVariable name="der(R_22)" valueReference="72" description="time derivative of R_22" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="55"/></ScalarVariable>
    <!-- 74 --><ScalarVariable name="der(R_23)" valueReference="73" description="time derivative of R_23" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="56"/></ScalarVariable>
    <!-- 75 --><ScalarVariable name="der(R_31)" valueReference="74" description="time derivative of R_31" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="57"/></ScalarVariable>
    <!-- 76 --><ScalarVariable name="der(R_32)" valueReference="75" description="time derivative of R_32" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="58"/></ScalarVariable>
    <!-- 77 --><ScalarVariable name="der(R_33)" valueReference="76" description="time derivative of R_33" causality="local" variability="continuous" initial="calculated"><Real unit="1/s" derivative="59"/></ScalarVariable>
    <!-- 78 --><ScalarVariable name="der(Omega_1)" valueReference="77" description="time derivative of Omega_1" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="60"/></ScalarVariable>
    <!-- 79 --><ScalarVariable name="der(Omega_2)" valueReference="78" description="time derivative of Omega_2" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="61"/></ScalarVariable>
    <!-- 80 --><ScalarVariable name="der(Omega_3)" valueReference="79" description="time derivative of Omega_3" causality="local" variability="continuous" initial="calculated"><Real unit="rad/s2" derivative="62"/></ScalarVariable>
    <!-- 81 --><ScalarVariable name="T_1" valueReference="80" description="thrust of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 82 --><ScalarVariable name="T_2" valueReference="81" description="thrust of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 83 --><ScalarVariable name="T_3" valueReference="82" description="thrust of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 84 --><ScalarVariable name="T_4" valueReference="83" description="thrust of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 85 --><ScalarVariable name="Q_1" valueReference="84" description="reaction torque of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 86 --><ScalarVariable name="Q_2" valueReference="85" description="reaction torque of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 87 --><ScalarVariable name="Q_3" valueReference="86" description="reaction torque of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 88 --><ScalarVariable name="Q_4" valueReference="87" description="reaction torque of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 89 --><ScalarVariable name="C_T_1" valueReference="88" description="thrust coefficient of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 90 --><ScalarVariable name="C_T_2" valueReference="89" description="thrust coefficient of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 91 --><ScalarVariable name="C_T_3" valueReference="90" description="thrust coefficient of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 92 --><ScalarVariable name="C_T_4" valueReference="91" description="thrust coefficient of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 93 --><ScalarVariable name="lambda_1" valueReference="92" description="induced inflow ratio of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 94 --><ScalarVariable name="lambda_2" valueReference="93" description="induced inflow ratio of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 95 --><ScalarVariable name="lambda_3" valueReference="94" description="induced inflow ratio of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 96 --><ScalarVariable name="lambda_4" valueReference="95" description="induced inflow ratio of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 97 --><ScalarVariable name="alpha_1" valueReference="96" description="blade flapping angle of rotor 1" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 98 --><ScalarVariable name="alpha_2" valueReference="97" description="blade flapping angle of rotor 2" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 99 --><ScalarVariable name="alpha_3" valueReference="98" description="blade flapping angle of rotor 3" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 100 --><ScalarVariable name="alpha_4" valueReference="99" description="blade flapping angle of rotor 4" causality="output" variability="continuous" initial="calculated"><Real unit="rad"/></ScalarVariable>
    <!-- 101 --><ScalarVariable name="F_1" valueReference="100" description="total external force U_e (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 102 --><ScalarVariable name="F_2" valueReference="101" description="total external force U_e (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 103 --><ScalarVariable name="F_3" valueReference="102" description="total external force U_e (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 104 --><ScalarVariable name="M_1" valueReference="103" description="total external moment M_e (body), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 105 --><ScalarVariable name="M_2" valueReference="104" description="total external moment M_e (body), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 106 --><ScalarVariable name="M_3" valueReference="105" description="total external moment M_e (body), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 107 --><ScalarVariable name="Delta1_1" valueReference="106" description="true disturbance U'_e - U_e (inertial), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 108 --><ScalarVariable name="Delta1_2" valueReference="107" description="true disturbance U'_e - U_e (inertial), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 109 --><ScalarVariable name="Delta1_3" valueReference="108" description="true disturbance U'_e - U_e (inertial), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N"/></ScalarVariable>
    <!-- 110 --><ScalarVariable name="Delta2_1" valueReference="109" description="true disturbance M'_e - M_e (body), component 1" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 111 --><ScalarVariable name="Delta2_2" valueReference="110" description="true disturbance M'_e - M_e (body), component 2" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 112 --><ScalarVariable name="Delta2_3" valueReference="111" description="true disturbance M'_e - M_e (body), component 3" causality="output" variability="continuous" initial="calculated"><Real unit="N.m"/></ScalarVariable>
    <!-- 113 --><ScalarVariable name="inflow_residual" valueReference="112" description="largest scaled residual of the inflow solve" causality="output" variability="continuous" initial="calculated"><Real unit="1"/></ScalarVariable>
    <!-- 114 --><ScalarVariable name="C_T_prime" valueReference="113" description="controller thrust constant C'_T from the hover closed form" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="N.s2/rad2"/></ScalarVariable>
    <!-- 115 --><ScalarVariable name="C_TQ" valueReference="114" description="controller torque-to-thrust ratio from the hover closed form" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="m"/></ScalarVariable>
    <!-- 116 --><ScalarVariable name="omega_hover" valueReference="115" description="rotor speed for hover in still air, m g = 4 C'_T w^2; computed from the parameters on every parameter change (readable from instantiation on, for the defaults the inputs' start value)" causality="calculatedParameter" variability="fixed" initial="calculated"><Real unit="rad/s"/></ScalarVariable>
    <!-- 117 --><ScalarVariable name="inflow_failures" valueReference="0" description="inflow solves that hit the iteration cap so far" causality="output" variability="discrete" initial="calculated"><Integer/></ScalarVariable>
    <!-- 118 --><ScalarVariable name="aero" valueReference="0" description="blade-element wind model on; off: the plant equals the controller model" causality="parameter" variability="fixed" initial="exact"><Boolean start="true"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="45" dependencies="45"/>
      <Unknown index="46" dependencies="46"/>
      <Unknown index="47" dependencies="47"/>
      <Unknown index="48" dependencies="48"/>
      <Unknown index="49" dependencies="49"/>
      <Unknown index="50" dependencies="50"/>
      <Unknown index="51" dependencies="51"/>
      <Unknown index="52" dependencies="52"/>
      <Unknown index="53" dependencies="53"/>
      <Unknown index="54" dependencies="54"/>
      <Unknown index="55" dependencies="55"/>
      <Unknown index="56" dependencies="56"/>
      <Unknown index="57" dependencies="57"/>
      <Unknown index="58" dependencies="58"/>
      <Unknown index="59" dependencies="59"/>
      <Unknown index="60" dependencies="60"/>
      <Unknown index="61" dependencies="61"/>
      <Unknown index="62" dependencies="62"/>
      <Unknown index="81" dependencies="38 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="82" dependencies="39 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="83" dependencies="40 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="84" dependencies="41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="85" dependencies="38 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="86" dependencies="39 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="87" dependencies="40 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="88" dependencies="41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="89" dependencies="38 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="90" dependencies="39 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="91" dependencies="40 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="92" dependencies="41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="93" dependencies="38 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="94" dependencies="39 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="95" dependencies="40 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="96" dependencies="41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="97" dependencies="38 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="98" dependencies="39 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="99" dependencies="40 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="100" dependencies="41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="101" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="102" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="103" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="104" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="105" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="106" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="107" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="108" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="109" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="110" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="111" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="112" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="113" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="117" dependencies=""/>
    </Outputs>
    <Derivatives>
      <Unknown index="63" dependencies="48"/>
      <Unknown index="64" dependencies="49"/>
      <Unknown index="65" dependencies="50"/>
      <Unknown index="66" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="67" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="68" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="69" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="70" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="71" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="72" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="73" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="74" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="75" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="76" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="77" dependencies="51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="78" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="79" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
      <Unknown index="80" dependencies="38 39 40 41 42 43 44 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="45" dependencies="20"/>
      <Unknown index="46" dependencies="21"/>
      <Unknown index="47" dependencies="22"/>
      <Unknown index="48" dependencies="23"/>
      <Unknown index="49" dependencies="24"/>
      <Unknown index="50" dependencies="25"/>
      <Unknown index="51" dependencies="26"/>
      <Unknown index="52" dependencies="27"/>
      <Unknown index="53" dependencies="28"/>
      <Unknown index="54" dependencies="29"/>
      <Unknown index="55" dependencies="30"/>
      <Unknown index="56" dependencies="31"/>
      <Unknown index="57" dependencies="32"/>
      <Unknown index="58" dependencies="33"/>
      <Unknown index="59" dependencies="34"/>
      <Unknown index="60" dependencies="35"/>
      <Unknown index="61" dependencies="36"/>
      <Unknown index="62" dependencies="37"/>
      <Unknown index="63" dependencies="23"/>
      <Unknown index="64" dependencies="24"/>
      <Unknown index="65" dependencies="25"/>
      <Unknown index="66" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="67" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="68" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="69" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="70" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="71" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="72" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="73" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="74" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="75" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="76" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="77" dependencies="26 27 28 29 30 31 32 33 34 35 36 37"/>
      <Unknown index="78" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="79" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="80" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="81" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 43 44 118"/>
      <Unknown index="82" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 39 42 43 44 118"/>
      <Unknown index="83" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 40 42 43 44 118"/>
      <Unknown index="84" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 42 43 44 118"/>
      <Unknown index="85" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 43 44 118"/>
      <Unknown index="86" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 39 42 43 44 118"/>
      <Unknown index="87" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 40 42 43 44 118"/>
      <Unknown index="88" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 42 43 44 118"/>
      <Unknown index="89" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 43 44 118"/>
      <Unknown index="90" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 39 42 43 44 118"/>
      <Unknown index="91" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 40 42 43 44 118"/>
      <Unknown index="92" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 42 43 44 118"/>
      <Unknown index="93" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 43 44 118"/>
      <Unknown index="94" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 39 42 43 44 118"/>
      <Unknown index="95" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 40 42 43 44 118"/>
      <Unknown index="96" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 42 43 44 118"/>
      <Unknown index="97" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 43 44 118"/>
      <Unknown index="98" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 39 42 43 44 118"/>
      <Unknown index="99" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 40 42 43 44 118"/>
      <Unknown index="100" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 41 42 43 44 118"/>
      <Unknown index="101" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="102" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="103" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="104" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="105" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="106" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="107" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="108" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="109" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="110" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="111" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="112" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="113" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 118"/>
      <Unknown index="114" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="115" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="116" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17"/>
      <Unknown index="117" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
