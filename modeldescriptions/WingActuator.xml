<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WingActuator" guid="{97a122df-8e6e-8dd3-80fa-802c869bba6f}"
  description="Wing actuator and thorax of a flapping insect: turns wingbeat commands into the stroke and rotation of both wings, rescheduled once per wingbeat"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="WingActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="F"><BaseUnit kg="-1" m="-2" s="4" A="2"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/><DisplayUnit name="mN" factor="1000.0"/></Unit>
    <Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
    <Unit name="N.m.s2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/><DisplayUnit name="mW" factor="1000.0"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/m"><BaseUnit rad="1" m="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s2"><BaseUnit rad="1" s="-2"/><DisplayUnit name="deg/s2" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State-machine transitions and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.05" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="cmd.frequency" valueReference="0" description="Commanded wingbeat frequency, taken up at the start of each wingbeat, where it must be positive (0 between wingbeats: no command yet, as a host sends before it has read the controller)" causality="input" variability="continuous">
      <Real unit="Hz" min="0.0" max="1000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="cmd.left.stroke_amplitude" valueReference="1" description="Commanded left wing stroke amplitude, peak to peak (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="0.0" max="3.141592653589793" start="2.0943951023931953"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="cmd.left.stroke_offset" valueReference="2" description="Commanded left wing mean stroke angle (positive toward the head) (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="cmd.left.split_cycle" valueReference="3" description="Commanded left wing split cycle: 0 symmetric, positive a faster (shorter) forward stroke; forward-stroke fraction (1 - s)/2 (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="1" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="cmd.left.angle_of_attack" valueReference="4" description="Commanded left wing angle of attack at mid-stroke (psi = alpha on the forward, pi - alpha on the backward stroke) (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="0.0" max="1.5707963267948966" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="cmd.left.rotation_timing" valueReference="5" description="Commanded left wing fraction of a cycle the wing rotation leads (+) or lags (-) stroke reversal (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="1" min="-0.25" max="0.25" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="cmd.right.stroke_amplitude" valueReference="6" description="Commanded right wing stroke amplitude, peak to peak (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="0.0" max="3.141592653589793" start="2.0943951023931953"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="cmd.right.stroke_offset" valueReference="7" description="Commanded right wing mean stroke angle (positive toward the head) (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="cmd.right.split_cycle" valueReference="8" description="Commanded right wing split cycle: 0 symmetric, positive a faster (shorter) forward stroke; forward-stroke fraction (1 - s)/2 (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="1" min="-0.5" max="0.5" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="cmd.right.angle_of_attack" valueReference="9" description="Commanded right wing angle of attack at mid-stroke (psi = alpha on the forward, pi - alpha on the backward stroke) (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="rad" min="0.0" max="1.5707963267948966" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="cmd.right.rotation_timing" valueReference="10" description="Commanded right wing fraction of a cycle the wing rotation leads (+) or lags (-) stroke reversal (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="1" min="-0.25" max="0.25" start="0.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="left.stroke" valueReference="11" description="Left wing stroke angle phi: span axis in the stroke plane, 0 lateral, positive toward the head" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="left.stroke_rate" valueReference="12" description="Left wing time derivative of the stroke angle" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="left.stroke_acceleration" valueReference="13" description="Left wing second time derivative of the stroke angle" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="left.rotation" valueReference="14" description="Left wing rotation angle psi: chord line (trailing to leading edge) from the stroke direction, positive dorsal" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="left.rotation_rate" valueReference="15" description="Left wing time derivative of the rotation angle" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="left.rotation_acceleration" valueReference="16" description="Left wing second time derivative of the rotation angle" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="right.stroke" valueReference="17" description="Right wing stroke angle phi: span axis in the stroke plane, 0 lateral, positive toward the head" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="right.stroke_rate" valueReference="18" description="Right wing time derivative of the stroke angle" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="right.stroke_acceleration" valueReference="19" description="Right wing second time derivative of the stroke angle" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="right.rotation" valueReference="20" description="Right wing rotation angle psi: chord line (trailing to leading edge) from the stroke direction, positive dorsal" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="right.rotation_rate" valueReference="21" description="Right wing time derivative of the rotation angle" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="right.rotation_acceleration" valueReference="22" description="Right wing second time derivative of the rotation angle" causality="output" variability="continuous">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="left.voltage" valueReference="23" description="Left stroke actuator drive voltage (electromechanical model; 0 in the kinematic model)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="right.voltage" valueReference="24" description="Right stroke actuator drive voltage (electromechanical model; 0 in the kinematic model)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="power" valueReference="25" description="Electrical power drawn by both stroke actuators, mean over the last step of V I with I = C dV/dt + a dx/dt: the charge of every voltage change plus the work on the wings (electromechanical model)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="mechanical_power" valueReference="26" description="Mechanical power the stroke actuators deliver to both wings, mean over the last step of torque times stroke rate (electromechanical model)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="model" valueReference="27" description="Wing drive: 1 = kinematic (the wings follow the commanded wingbeat exactly), 2 = electromechanical (drive voltages, piezo actuators, transmission, resonant wing-thorax driven by the inverse of its response)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="thorax.resonance" valueReference="28" description="Designed wing-thorax resonance frequency (tuned to the MFI's 150 Hz wingbeat)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="1.0" max="5000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="thorax.quality_factor" valueReference="29" description="Quality factor of the wing-thorax structure without the air (Fearing's MFI actuators: 19-22)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.5" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="thorax.aero_damping" valueReference="30" description="Quadratic aerodynamic damping of the stroke, torque = b phi_dot |phi_dot|, the air of the electromechanical model without air_coupling (default: 1/2 rho C_D c R^4 r3^3 of the MFI wing, C_D = 1.7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2" min="0.0" max="1.0" start="9.677115360000001e-12"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="actuator.blocking_force" valueReference="31" description="Piezo actuator blocking force at the maximum voltage (Fearing's MFI bimorphs: 43 mN)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-06" max="100.0" start="0.043"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="actuator.stiffness" valueReference="32" description="Piezo actuator stiffness (Fearing's MFI bimorphs: 122 N/m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.001" max="10000000.0" start="122.0"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="actuator.max_voltage" valueReference="33" description="Drive voltage limit; the blocking force is given at this voltage (150 V). A command whose steady wingbeat needs more is flown with its offset and split cycle scaled down (asymmetry_scale), one warning per episode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1.0" max="10000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="actuator.capacitance" valueReference="34" description="Piezo actuator capacitance (assumption: 10 nF)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="F" min="0.0" max="0.001" start="1e-08"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="transmission.ratio" valueReference="35" description="Stroke angle per actuator displacement of the four-bar and slider-crank (1000 rad/m: a 1 mm output link)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" min="1.0" max="10000000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="rotation.natural_frequency" valueReference="36" description="Bandwidth of the rotation actuator, a second-order servo following the commanded rotation (assumption: 600 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="1.0" max="100000.0" start="600.0"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="rotation.damping_ratio" valueReference="37" description="Damping ratio of the rotation servo (assumption: 0.7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="10.0" start="0.7"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="rotation_duration" valueReference="38" description="Fraction of a wingbeat each wing rotation (pronation, supination) takes (Dickinson et al. 1999: about 0.2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="0.5" start="0.2"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="left.stroke_moment" valueReference="39" description="Left wing aerodynamic moment about its stroke axis, positive along a positive stroke rate, without the added-mass term in the stroke acceleration (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="left.rotation_moment" valueReference="40" description="Left wing aerodynamic moment about its span (rotation) axis, positive along a positive rotation rate (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="left.stroke_added_inertia" valueReference="41" description="Left wing added-mass inertia about its stroke axis, added to the thorax's own (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="right.stroke_moment" valueReference="42" description="Right wing aerodynamic moment about its stroke axis, positive along a positive stroke rate, without the added-mass term in the stroke acceleration (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="right.rotation_moment" valueReference="43" description="Right wing aerodynamic moment about its span (rotation) axis, positive along a positive rotation rate (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="right.stroke_added_inertia" valueReference="44" description="Right wing added-mass inertia about its stroke axis, added to the thorax's own (from Aerodynamics; used with air_coupling)" causality="input" variability="continuous">
      <Real unit="kg.m2" min="0.0" start="0.0"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="air_coupling" valueReference="45" description="Electromechanical model: true = the wings are loaded by the stroke_moment, rotation_moment and stroke_added_inertia inputs (connect them to Aerodynamics); false = by the internal quadratic damping thorax.aero_damping (inputs unused)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="rotation.inertia" valueReference="46" description="Inertia of the wing and the rotation actuator about the wing's span axis, through which the air's rotation moment acts on the servo (assumption: a 0.5 mg wing of 3 mm chord about its quarter chord, 6e-13)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-18" max="1.0" start="6e-13"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="left.required_voltage" valueReference="47" description="Left voltage the commanded stroke needs at the end of the last step (electromechanical model: for the wingbeat the drive flies, within actuator.max_voltage but for the air it cannot foresee, beyond which it clips)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="right.required_voltage" valueReference="48" description="Right voltage the commanded stroke needs at the end of the last step (electromechanical model: for the wingbeat the drive flies, within actuator.max_voltage but for the air it cannot foresee, beyond which it clips)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="asymmetry_scale" valueReference="49" description="Fraction of the commanded stroke offset and split cycle the drive flies, the smaller of both wings', for the command at the inputs (taken up at the next wingbeat): 1 as commanded; below 1 the command needs more than actuator.max_voltage and the drive scales its offset and split cycle down together, signs kept, until it fits (electromechanical model; 1 in the kinematic model)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="amplitude_scale" valueReference="50" description="Fraction of the commanded stroke amplitude the drive flies, the smaller of both wings': below 1 only where even the symmetric stroke needs more than actuator.max_voltage (then asymmetry_scale is 0) (electromechanical model; 1 in the kinematic model)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="actuator.available" valueReference="51" description="Whether the insect has the electromechanical drive of the thorax and actuator parameters: a parameter set without a sourced actuator and thorax marks it false, and model = 2 is then refused with the reason" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="bus.voltage" valueReference="52" description="Voltage of the supply's bus, taken up at each step: the drive applies at most the smaller of it and actuator.max_voltage, so a draining supply shortens the stroke (PowerSupply's bus.voltage; where nothing feeds it, 1e6 V: no limit) (electromechanical model)" causality="input" variability="continuous">
      <Real unit="V" min="0.0" max="1000000000.0" start="1000000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies=""/>
      <Unknown index="27" dependencies=""/>
      <Unknown index="48" dependencies=""/>
      <Unknown index="49" dependencies=""/>
      <Unknown index="50" dependencies=""/>
      <Unknown index="51" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="13" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="14" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="15" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="16" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="17" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="18" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="19" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="20" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="21" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="22" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="23" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="24" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="25" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="26" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="27" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="48" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="49" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="50" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
      <Unknown index="51" dependencies="28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
