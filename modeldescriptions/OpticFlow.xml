<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="OpticFlow" guid="{587043bc-b361-8c72-bc30-bc12fc0789af}"
  description="Visual environment (a striped tunnel) and the insect's two arrays of Hassenstein-Reichardt motion detectors"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="OpticFlow" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000.0"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State-machine transitions and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="1.0" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="position.x" valueReference="0" description="Position of the insect (its eyes are at the centre of mass), world frame, x component" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="position.y" valueReference="1" description="Position of the insect (its eyes are at the centre of mass), world frame, y component" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="position.z" valueReference="2" description="Position of the insect (its eyes are at the centre of mass), world frame, z component" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="quaternion.w" valueReference="3" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, w component" causality="input" variability="continuous">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="quaternion.x" valueReference="4" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, x component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="quaternion.y" valueReference="5" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, y component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="quaternion.z" valueReference="6" description="Attitude quaternion (w, x, y, z) taking body vectors to world vectors, z component" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="left_eye.response" valueReference="7" description="Summed output of the left eye's detectors (luminance squared, in units of the mean luminance squared); positive for image motion toward larger azimuth (leftward, counterclockwise seen from above)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="right_eye.response" valueReference="8" description="Summed output of the right eye's detectors; positive for image motion toward larger azimuth (in forward flight the right eye reads negative)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="tunnel.width" valueReference="9" description="Distance between the walls; the left wall is at y = +width/2, the right at y = -width/2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="100.0" start="0.1"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="grating.period" valueReference="10" description="Spatial period of the stripes along x on every surface" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-05" max="100.0" start="0.02"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="grating.contrast" valueReference="11" description="Michelson contrast of the stripes" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="grating.mean_luminance" valueReference="12" description="Mean luminance of the stripes (the unit of the responses)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="grating.waveform" valueReference="13" description="Stripe profile: 1 = sine, 2 = square" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="left_wall.drift_speed" valueReference="14" description="Speed of the left wall's pattern along +x (a moving-wall experiment; by default it drifts backward, so a first run shows the eyes responding)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-100.0" max="100.0" start="-0.16"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="right_wall.drift_speed" valueReference="15" description="Speed of the right wall's pattern along +x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-100.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="floor.enabled" valueReference="16" description="Add a striped floor" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="floor.height" valueReference="17" description="Height of the floor (world z)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-100.0" max="100.0" start="-0.05"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="ceiling.enabled" valueReference="18" description="Add a striped ceiling" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="ceiling.height" valueReference="19" description="Height of the ceiling (world z)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-100.0" max="100.0" start="0.05"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="background.luminance" valueReference="20" description="Luminance seen along a ray that meets no surface" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="left_eye.azimuth" valueReference="21" description="Viewing azimuth of the middle of the left array, body frame, counterclockwise about +z from the head" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="1.5707963267948966"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="left_eye.elevation" valueReference="22" description="Viewing elevation of the left array, body frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="right_eye.azimuth" valueReference="23" description="Viewing azimuth of the middle of the right array, body frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-3.141592653589793" max="3.141592653589793" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="right_eye.elevation" valueReference="24" description="Viewing elevation of the right array, body frame" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="eye.detectors" valueReference="25" description="Detectors per eye (receptors = detectors + 1; the seed's array: 20)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="500" start="20"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="eye.spacing" valueReference="26" description="Angle between neighbouring receptors (the seed's array, after Harrison and Koch: 1.5 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0001" max="0.5" start="0.026179938779914945"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="eye.acceptance" valueReference="27" description="Full width at half maximum of each receptor's Gaussian acceptance (0: a single ray)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" max="0.5" start="0.026179938779914945"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="photoreceptor.enabled" valueReference="28" description="Pass the luminance through the photoreceptors' band-pass filter" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="photoreceptor.high_pass_corner" valueReference="29" description="High-pass corner of the photoreceptor band-pass (assumption: 1 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.001" max="10000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="photoreceptor.low_pass_corner" valueReference="30" description="Low-pass corner of the photoreceptor band-pass (assumption: 40 Hz)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.001" max="100000.0" start="40.0"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="delay.time_constant" valueReference="31" description="Time constant of the detectors' first-order low-pass delay (biological: 30-35 ms)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-05" max="10.0" start="0.035"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="ventral_eye.response" valueReference="32" description="Summed output of the ventral eye's detectors, a row along the body's x axis looking straight down (receptors at elevations -90 deg -+ half the row in the body's x-z plane); positive for image motion from front to back (forward flight over the floor)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="ventral_eye.enabled" valueReference="33" description="Trace the ventral eye (its response is 0 when off)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="head.pitch" valueReference="34" description="Pitch of the head (the frame of every eye) relative to the body, about the body's y axis, positive nose down: an insect that hovers body-up holds its head so that its eyes look level (Drosophila: the hover body pitch, 47.5 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <ScalarVariable name="head.stabilization_time" valueReference="35" description="Gaze stabilisation: time constant of the first-order low-pass through which the head follows the body's attitude, so the eyes turn with the body's manoeuvres but hold still against its faster oscillation within the wingbeat (flies counter-rotate the head against body rotation sensed by the halteres, Hengstenberg 1988); 0 fixes the head to the body (the default: 0.1 s, Drosophila's, which the MFI and RoboBee sets share)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="tunnel.enabled" valueReference="36" description="Put the tunnel's walls in the scene (off: open ground, as in hover)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="floor.plaid" valueReference="37" description="Cross the floor's stripes with the same stripes along y, each at half the contrast (a plaid), so the ventral eye sees motion along y as well as x" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ventral_eye.across.enabled" valueReference="38" description="Trace the ventral eye's second row, along the body's y axis (its response is 0 when off)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="ventral_eye.across.response" valueReference="39" description="Summed output of the ventral eye's across row, along the body's y axis looking straight down (receptors at elevations -90 deg -+ half the row in the body's y-z plane); positive for image motion from left to right (leftward flight over the floor)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="ventral_eye.contraction" valueReference="40" description="The ventral rows' detectors on the front (along row) and left (across row) halves less those on the back and right halves: positive when the floor's image contracts toward the nadir (climbing), negative when it expands (descending)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="40" dependencies=""/>
      <Unknown index="41" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 34"/>
      <Unknown index="9" dependencies="10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 34"/>
      <Unknown index="33" dependencies="10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 34"/>
      <Unknown index="40" dependencies="10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 34 37 38 39"/>
      <Unknown index="41" dependencies="10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 34 37 38 39"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
