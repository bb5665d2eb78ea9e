<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="WingActuator" guid="{a5e2c7d1-8f3b-4e6a-b0c9-7d4f1e2a3b58}"
  description="Wing actuator and thorax of a flapping insect: turns wingbeat commands into the stroke and rotation of both wings, rescheduled once per wingbeat"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="WingActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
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
    <ScalarVariable name="cmd.frequency" valueReference="0" description="Commanded wingbeat frequency (taken up at the next wingbeat)" causality="input" variability="continuous">
      <Real unit="Hz" min="1.0" max="1000.0" start="150.0"/>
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
    <ScalarVariable name="rotation_duration" valueReference="23" description="Fraction of a wingbeat each wing rotation (pronation, supination) takes (Dickinson et al. 1999: about 0.2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="0.5" start="0.2"/>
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
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12" dependencies="24"/>
      <Unknown index="13" dependencies="24"/>
      <Unknown index="14" dependencies="24"/>
      <Unknown index="15" dependencies="24"/>
      <Unknown index="16" dependencies="24"/>
      <Unknown index="17" dependencies="24"/>
      <Unknown index="18" dependencies="24"/>
      <Unknown index="19" dependencies="24"/>
      <Unknown index="20" dependencies="24"/>
      <Unknown index="21" dependencies="24"/>
      <Unknown index="22" dependencies="24"/>
      <Unknown index="23" dependencies="24"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
