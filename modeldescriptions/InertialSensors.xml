<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="InertialSensors" guid="{028277e9-82f1-80c5-8c45-7abcf0b87921}"
  description="Inertial and light sensors of a flying insect: halteres as a rate gyro, accelerometer, ocelli and magnetic compass, with seeded noise"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="InertialSensors" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="T"><BaseUnit kg="1" s="-2" A="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State-machine transitions and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.1" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="quaternion.w" valueReference="0" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, w component" causality="input" variability="continuous">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="quaternion.x" valueReference="1" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, x component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="quaternion.y" valueReference="2" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, y component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="quaternion.z" valueReference="3" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, z component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="angular_velocity.x" valueReference="4" description="Angular velocity of the body, body frame, x component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="angular_velocity.y" valueReference="5" description="Angular velocity of the body, body frame, y component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="angular_velocity.z" valueReference="6" description="Angular velocity of the body, body frame, z component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="specific_force.x" valueReference="7" description="Specific force (what an ideal accelerometer reads), body frame, x component" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="specific_force.y" valueReference="8" description="Specific force (what an ideal accelerometer reads), body frame, y component" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="specific_force.z" valueReference="9" description="Specific force (what an ideal accelerometer reads), body frame, z component" causality="input" variability="continuous">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="gyro.x" valueReference="10" description="Haltere (rate gyro) reading, body frame, x component" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="gyro.y" valueReference="11" description="Haltere (rate gyro) reading, body frame, y component" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="gyro.z" valueReference="12" description="Haltere (rate gyro) reading, body frame, z component" causality="output" variability="continuous">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="accelerometer.x" valueReference="13" description="Accelerometer reading, body frame, x component" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="accelerometer.y" valueReference="14" description="Accelerometer reading, body frame, y component" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="accelerometer.z" valueReference="15" description="Accelerometer reading, body frame, z component" causality="output" variability="continuous">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="ocelli.roll" valueReference="16" description="Roll read by the ocelli from the sky-ground gradient (positive right wing down)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="ocelli.pitch" valueReference="17" description="Pitch read by the ocelli from the sky-ground gradient (positive nose down)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="compass.x" valueReference="18" description="Normalised magnetic field in the body frame, x component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="compass.y" valueReference="19" description="Normalised magnetic field in the body frame, y component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="compass.z" valueReference="20" description="Normalised magnetic field in the body frame, z component" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="heading" valueReference="21" description="Heading of the body x axis from magnetic north, counterclockwise about up, tilt-compensated with the ocelli's roll and pitch (equals yaw when the declination is 0)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="seed" valueReference="22" description="Seed of the noise generators: the same seed repeats the same samples" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="gyro.bandwidth" valueReference="23" description="First-order bandwidth of the rate gyro" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.01" max="100000.0" start="100.0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="gyro.noise" valueReference="24" description="Standard deviation of the white noise on each gyro sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="0.0" max="100.0" start="0.01"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="gyro.bias.x" valueReference="25" description="Gyro bias, x component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="gyro.bias.y" valueReference="26" description="Gyro bias, y component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="gyro.bias.z" valueReference="27" description="Gyro bias, z component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="accelerometer.noise" valueReference="28" description="Standard deviation of the white noise on each accelerometer sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="1000.0" start="0.05"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="accelerometer.bias.x" valueReference="29" description="Accelerometer bias, x component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="accelerometer.bias.y" valueReference="30" description="Accelerometer bias, y component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="accelerometer.bias.z" valueReference="31" description="Accelerometer bias, z component" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="ocelli.elevation" valueReference="32" description="Elevation of the three ocelli's optical axes above the body's x-y plane" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.01" max="1.5" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="ocelli.sky_luminance" valueReference="33" description="Luminance looking straight up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="ocelli.ground_luminance" valueReference="34" description="Luminance looking straight down" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000000.0" start="0.1"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="ocelli.noise" valueReference="35" description="Standard deviation of the white noise on each ocellus' luminance sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="compass.field_strength" valueReference="36" description="Strength of the Earth's magnetic field" causality="parameter" variability="fixed" initial="exact">
      <Real unit="T" min="1e-09" max="0.01" start="5e-05"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="compass.inclination" valueReference="37" description="Inclination of the field below the horizon" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="compass.declination" valueReference="38" description="Direction of magnetic north from world +x, counterclockwise about up" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="0.0"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="compass.noise" valueReference="39" description="Standard deviation of the white noise on each component of the normalised field" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.001"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="8 9 10"/>
      <Unknown index="15" dependencies="8 9 10"/>
      <Unknown index="16" dependencies="8 9 10"/>
      <Unknown index="17" dependencies="1 2 3 4"/>
      <Unknown index="18" dependencies="1 2 3 4"/>
      <Unknown index="19" dependencies="1 2 3 4"/>
      <Unknown index="20" dependencies="1 2 3 4"/>
      <Unknown index="21" dependencies="1 2 3 4"/>
      <Unknown index="22" dependencies="1 2 3 4"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="11" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="12" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="13" dependencies="23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="14" dependencies="8 9 10 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="15" dependencies="8 9 10 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="16" dependencies="8 9 10 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="17" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="18" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="19" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="20" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="21" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="22" dependencies="1 2 3 4 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
