<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlightController" guid="{c63137d1-05d4-8e97-a32b-2d0c2c8d66cf}"
  description="Flight control of a flapping insect: hover and tunnel centring from its sensors, rescheduling the wingbeat once per wingbeat"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="FlightController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="1/m"><BaseUnit m="-1"/></Unit>
    <Unit name="1/rad"><BaseUnit rad="-1"/></Unit>
    <Unit name="F"><BaseUnit kg="-1" m="-2" s="4" A="2"/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/><DisplayUnit name="mN" factor="1000.0"/></Unit>
    <Unit name="N.m.s2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/><DisplayUnit name="mg" factor="1000000.0"/></Unit>
    <Unit name="kg.m2"><BaseUnit kg="1" m="2"/></Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="m"><BaseUnit m="1"/><DisplayUnit name="mm" factor="1000.0"/></Unit>
    <Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="rad"><BaseUnit rad="1"/><DisplayUnit name="deg" factor="57.29577951308232"/></Unit>
    <Unit name="rad.s/m"><BaseUnit rad="1" m="-1" s="1"/></Unit>
    <Unit name="rad/m"><BaseUnit rad="1" m="-1"/></Unit>
    <Unit name="rad/s"><BaseUnit rad="1" s="-1"/><DisplayUnit name="deg/s" factor="57.29577951308232"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="s/m"><BaseUnit s="1" m="-1"/></Unit>
    <Unit name="s/rad"><BaseUnit s="1" rad="-1"/></Unit>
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
  <VendorAnnotations>
    <!-- The true state is read only while use_ground_truth is true: the project's master
         leaves these inputs unset while it is false (other masters set them, to no effect) -->
    <Tool name="org.vifs-fmi">
      <InputsReadOnlyWhile parameter="use_ground_truth"
        inputs="position.x position.y position.z velocity.x velocity.y velocity.z quaternion.w quaternion.x quaternion.y quaternion.z"/>
    </Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="gyro.x" valueReference="0" description="Haltere (rate gyro) reading, body frame, x component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="gyro.y" valueReference="1" description="Haltere (rate gyro) reading, body frame, y component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="gyro.z" valueReference="2" description="Haltere (rate gyro) reading, body frame, z component" causality="input" variability="continuous">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="accelerometer.x" valueReference="3" description="Accelerometer reading, body frame, x component" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="accelerometer.y" valueReference="4" description="Accelerometer reading, body frame, y component" causality="input" variability="continuous">
      <Real unit="m/s2" start="0.0"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="accelerometer.z" valueReference="5" description="Accelerometer reading, body frame, z component" causality="input" variability="continuous">
      <Real unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="ocelli.roll" valueReference="6" description="Roll from the ocelli (positive right wing down)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="ocelli.pitch" valueReference="7" description="Pitch from the ocelli (positive nose down)" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="heading" valueReference="8" description="Compass heading from magnetic north, counterclockwise about up" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="left_eye.response" valueReference="9" description="Summed EMD output of the left eye (tunnel mode)" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="right_eye.response" valueReference="10" description="Summed EMD output of the right eye (tunnel mode)" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="position.x" valueReference="11" description="True position, world frame, x component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="position.y" valueReference="12" description="True position, world frame, y component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="position.z" valueReference="13" description="True position, world frame, z component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="velocity.x" valueReference="14" description="True velocity, world frame, x component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="velocity.y" valueReference="15" description="True velocity, world frame, y component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="velocity.z" valueReference="16" description="True velocity, world frame, z component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 18 -->
    <ScalarVariable name="quaternion.w" valueReference="17" description="True attitude quaternion, w component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="1" start="1.0"/>
    </ScalarVariable>
    <!-- 19 -->
    <ScalarVariable name="quaternion.x" valueReference="18" description="True attitude quaternion, x component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 20 -->
    <ScalarVariable name="quaternion.y" valueReference="19" description="True attitude quaternion, y component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 21 -->
    <ScalarVariable name="quaternion.z" valueReference="20" description="True attitude quaternion, z component (used only with use_ground_truth)" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 22 -->
    <ScalarVariable name="reference.position.x" valueReference="21" description="Position to hold, world frame, x component (hover: x, y, z; tunnel: z)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 23 -->
    <ScalarVariable name="reference.position.y" valueReference="22" description="Position to hold, world frame, y component (hover: x, y, z; tunnel: z)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 24 -->
    <ScalarVariable name="reference.position.z" valueReference="23" description="Position to hold, world frame, z component (hover: x, y, z; tunnel: z)" causality="input" variability="continuous">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 25 -->
    <ScalarVariable name="reference.yaw" valueReference="24" description="Heading to hold" causality="input" variability="continuous">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 26 -->
    <ScalarVariable name="reference.speed" valueReference="25" description="Forward speed along world x in tunnel mode" causality="input" variability="continuous">
      <Real unit="m/s" min="-5.0" max="5.0" start="0.2"/>
    </ScalarVariable>
    <!-- 27 -->
    <ScalarVariable name="reference.image_motion" valueReference="26" description="Tunnel mode: mean EMD response of the two eyes to hold (Srinivasan's constant image motion); 0 regulates reference.speed from the inertial estimate instead" causality="input" variability="continuous">
      <Real unit="1" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 28 -->
    <ScalarVariable name="cmd.frequency" valueReference="27" description="Commanded wingbeat frequency" causality="output" variability="continuous">
      <Real unit="Hz"/>
    </ScalarVariable>
    <!-- 29 -->
    <ScalarVariable name="cmd.left.stroke_amplitude" valueReference="28" description="Commanded left wing stroke amplitude, peak to peak" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 30 -->
    <ScalarVariable name="cmd.left.stroke_offset" valueReference="29" description="Commanded left wing mean stroke angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 31 -->
    <ScalarVariable name="cmd.left.split_cycle" valueReference="30" description="Commanded left wing split cycle" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 32 -->
    <ScalarVariable name="cmd.left.angle_of_attack" valueReference="31" description="Commanded left wing angle of attack at mid-stroke" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 33 -->
    <ScalarVariable name="cmd.left.rotation_timing" valueReference="32" description="Commanded left wing rotation timing" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 34 -->
    <ScalarVariable name="cmd.right.stroke_amplitude" valueReference="33" description="Commanded right wing stroke amplitude, peak to peak" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 35 -->
    <ScalarVariable name="cmd.right.stroke_offset" valueReference="34" description="Commanded right wing mean stroke angle" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 36 -->
    <ScalarVariable name="cmd.right.split_cycle" valueReference="35" description="Commanded right wing split cycle" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 37 -->
    <ScalarVariable name="cmd.right.angle_of_attack" valueReference="36" description="Commanded right wing angle of attack at mid-stroke" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 38 -->
    <ScalarVariable name="cmd.right.rotation_timing" valueReference="37" description="Commanded right wing rotation timing" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 39 -->
    <ScalarVariable name="estimate.position.x" valueReference="38" description="Estimated position (dead reckoning of the accelerometer), world x" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 40 -->
    <ScalarVariable name="estimate.position.y" valueReference="39" description="Estimated position, world y" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 41 -->
    <ScalarVariable name="estimate.position.z" valueReference="40" description="Estimated position, world z" causality="output" variability="continuous">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- 42 -->
    <ScalarVariable name="estimate.roll" valueReference="41" description="Estimated roll (gyro corrected toward the ocelli)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 43 -->
    <ScalarVariable name="estimate.pitch" valueReference="42" description="Estimated pitch (gyro corrected toward the ocelli)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 44 -->
    <ScalarVariable name="estimate.yaw" valueReference="43" description="Estimated yaw (gyro corrected toward the compass)" causality="output" variability="continuous">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- 45 -->
    <ScalarVariable name="imbalance" valueReference="44" description="Tunnel mode: (|left| - |right|) / (|left| + |right|) of the eyes' responses, wingbeat-averaged (positive: the left wall is farther)" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 46 -->
    <ScalarVariable name="mode" valueReference="45" description="1 = hover (hold reference.position), 2 = tunnel (centre between the walls from the eyes, hold the forward speed)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 47 -->
    <ScalarVariable name="use_ground_truth" valueReference="46" description="Use the true position, velocity and attitude inputs instead of the estimate from the sensors" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 48 -->
    <ScalarVariable name="model.mass" valueReference="47" description="The controller's model of the insect: mass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" min="1e-08" max="10.0" start="0.0001"/>
    </ScalarVariable>
    <!-- 49 -->
    <ScalarVariable name="model.inertia.xx" valueReference="48" description="Model principal moment of inertia xx" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-20" max="1.0" start="2e-10"/>
    </ScalarVariable>
    <!-- 50 -->
    <ScalarVariable name="model.inertia.yy" valueReference="49" description="Model principal moment of inertia yy" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-20" max="1.0" start="9.33e-10"/>
    </ScalarVariable>
    <!-- 51 -->
    <ScalarVariable name="model.inertia.zz" valueReference="50" description="Model principal moment of inertia zz" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="1e-20" max="1.0" start="9.33e-10"/>
    </ScalarVariable>
    <!-- 52 -->
    <ScalarVariable name="model.gravity" valueReference="51" description="Model gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" min="0.0" max="100.0" start="9.81"/>
    </ScalarVariable>
    <!-- 53 -->
    <ScalarVariable name="model.air_density" valueReference="52" description="Model air density" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" min="0.001" max="2000.0" start="1.2"/>
    </ScalarVariable>
    <!-- 54 -->
    <ScalarVariable name="model.wing.length" valueReference="53" description="Model wing length" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0001" max="1.0" start="0.011"/>
    </ScalarVariable>
    <!-- 55 -->
    <ScalarVariable name="model.wing.mean_chord" valueReference="54" description="Model mean chord" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-05" max="1.0" start="0.003"/>
    </ScalarVariable>
    <!-- 56 -->
    <ScalarVariable name="model.wing.r1" valueReference="55" description="Model non-dimensional first moment radius (beta planform)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.2" max="0.8" start="0.5"/>
    </ScalarVariable>
    <!-- 57 -->
    <ScalarVariable name="model.wing.r2" valueReference="56" description="Model non-dimensional second moment radius" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.2" max="0.9" start="0.559"/>
    </ScalarVariable>
    <!-- 58 -->
    <ScalarVariable name="model.hinge.y" valueReference="57" description="Model lateral hinge position" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.0" max="0.1" start="0.002"/>
    </ScalarVariable>
    <!-- 59 -->
    <ScalarVariable name="model.stroke_plane_angle" valueReference="58" description="Stroke-plane tilt relative to the body (the controller holds the body at minus this pitch, so the stroke plane is level)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 60 -->
    <ScalarVariable name="model.coefficient_model" valueReference="59" description="Model translational coefficients: 1 = Dickinson 1999, 2 = Deng 2006, 3 = Whitney &amp; Wood 2010, 4 = Wang 2004" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="4" start="1"/>
    </ScalarVariable>
    <!-- 61 -->
    <ScalarVariable name="wingbeat.frequency" valueReference="60" description="Wingbeat frequency the controller commands (and its update rate)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="1.0" max="1000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 62 -->
    <ScalarVariable name="wingbeat.angle_of_attack" valueReference="61" description="Angle of attack the controller commands" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" max="1.5707963267948966" start="0.7853981633974483"/>
    </ScalarVariable>
    <!-- 63 -->
    <ScalarVariable name="estimator.correction_time" valueReference="62" description="Time constant with which the integrated gyro attitude is pulled toward the ocelli and compass" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="100.0" start="0.2"/>
    </ScalarVariable>
    <!-- 64 -->
    <ScalarVariable name="tunnel.width" valueReference="63" description="Tunnel width: half of it times the eyes' imbalance is the offset from the midline toward which the lateral position estimate is pulled (crossover a fifth of the position loop's natural frequency)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.001" max="100.0" start="0.1"/>
    </ScalarVariable>
    <!-- 65 -->
    <ScalarVariable name="ventral_eye.response" valueReference="64" description="Summed EMD output of the ventral eye (image motion of the floor's grating, front to back positive), for the height loop" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 66 -->
    <ScalarVariable name="ventral.enabled" valueReference="65" description="Tunnel mode: pull the estimated height toward the clearance the ventral eye reads, so the lift loop holds the floor's image motion at what the walls' would be at ventral.clearance (the optic-flow regulator of Franceschini, Ruffier and Serres 2007): floor and walls striped alike move past at one temporal frequency, so the ventral response over the lateral eyes' mean is the clearance over the half-width (small-angle regime), with no set point; false keeps the inertial estimate alone" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 67 -->
    <ScalarVariable name="estimator.gyro_bandwidth" valueReference="66" description="First-order bandwidth of the rate gyro, which the estimator inverts before integrating the attitude (its lag at the wingbeat biases the dead-reckoned acceleration: 0.015 m/s^2 vertically in the tunnel flight at 100 Hz); 0 takes the reading as the rate. In the tunnel flight 100 Hz (InertialSensors' default) removes most of the altitude drift; the ventral eye's correction removes it without, and the gust's peak offset is 5.7 mm either way" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 68 -->
    <ScalarVariable name="ventral.clearance" valueReference="67" description="Height of reference.position.z above the floor: the clearance the ventral loop holds" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-05" max="100.0" start="0.05"/>
    </ScalarVariable>
    <!-- 69 -->
    <ScalarVariable name="ventral.crossover" valueReference="68" description="Crossover of the complementary filter that pulls the estimated height toward the ventral eye's: below it the eye, above it the accelerometer; 0 takes it from the wingbeat, a 1500th of the wingbeat frequency (0.1 Hz at 150 Hz) (five times below the lateral eyes' crossover: the floor's image also moves with the body's pitch, which the speed loop changes at the translational loops' frequencies)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0.0" max="100.0" start="0.0"/>
    </ScalarVariable>
    <!-- 70 -->
    <ScalarVariable name="ventral.start_time" valueReference="69" description="Time after the start from which the ventral eye is read (after the eyes' onset transient: about five photoreceptor high-pass time constants); over twice this time its reading is compared with dead reckoning (the estimate less the corrections' share), which gives the scale of the reading that corrects the height, the corrections phased in as the scale is learned" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1000000.0" start="0.5"/>
    </ScalarVariable>
    <!-- 71 -->
    <ScalarVariable name="law" valueReference="70" description="Control law: 1 = PD loops on the wingbeat-averaged model (gains from the wingbeat frequency), 2 = LQR: the discrete linear-quadratic regulator of the averaged model's hover linearisation (trim and model from the model.* parameters, sampled once per wingbeat, weights lqr.*), computed at initialisation, 3 = linear policy: commands = trim + policy.bias + K (readings - policy.offset), K the policy.gain.* parameters, from the gyro, accelerometer, ocelli, compass and lateral eyes read at the update, once per wingbeat, limited to what the drive can do" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="3" start="1"/>
    </ScalarVariable>
    <!-- 72 -->
    <ScalarVariable name="model.hinge.z" valueReference="71" description="Model height of the hinges above the centre of mass (LQR law's linear model)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-0.1" max="0.1" start="0.001"/>
    </ScalarVariable>
    <!-- 73 -->
    <ScalarVariable name="model.wing.rotation_axis" valueReference="72" description="Model rotation axis behind the leading edge over the chord (LQR law's linear model)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.25"/>
    </ScalarVariable>
    <!-- 74 -->
    <ScalarVariable name="model.rotation_duration" valueReference="73" description="Model fraction of a wingbeat a wing rotation takes (LQR law's linear model)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="0.5" start="0.2"/>
    </ScalarVariable>
    <!-- 75 -->
    <ScalarVariable name="lqr.position" valueReference="74" description="LQR weight (Bryson's rule): the position deviation that costs as much as each of the others" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-09" max="1.0" start="0.0005"/>
    </ScalarVariable>
    <!-- 76 -->
    <ScalarVariable name="lqr.velocity" valueReference="75" description="LQR weight: the acceptable velocity deviation" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1e-09" max="100.0" start="0.02"/>
    </ScalarVariable>
    <!-- 77 -->
    <ScalarVariable name="lqr.tilt" valueReference="76" description="LQR weight: the acceptable attitude deviation" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="1e-09" max="3.0" start="0.2"/>
    </ScalarVariable>
    <!-- 78 -->
    <ScalarVariable name="lqr.angular_velocity" valueReference="77" description="LQR weight: the acceptable body-rate deviation" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" min="1e-09" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- 79 -->
    <ScalarVariable name="lqr.stroke" valueReference="78" description="LQR weight: the acceptable change of stroke amplitude, differential amplitude and offset from the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="1e-09" max="3.0" start="0.07"/>
    </ScalarVariable>
    <!-- 80 -->
    <ScalarVariable name="lqr.split_cycle" valueReference="79" description="LQR weight: the acceptable split cycle" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="1e-09" max="0.5" start="0.05"/>
    </ScalarVariable>
    <!-- 81 -->
    <ScalarVariable name="model.drive" valueReference="80" description="Model of the wing drive that bounds the commands: 1 = the kinematic wings (stroke offset within 30 deg, split cycle within 0.3, amplitude up to 162 deg); 2 = the electromechanical drive of the model.thorax.*, model.actuator.* and model.transmission.* parameters (the offset, split cycle and amplitude its voltage limit allows at the commanded amplitude and frequency: give it with wings.model = 2)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- 82 -->
    <ScalarVariable name="model.thorax.resonance" valueReference="81" description="Model of the wing drive (model.drive = 2): the WingActuator's thorax.resonance. Designed wing-thorax resonance frequency (tuned to the MFI's 150 Hz wingbeat)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="1.0" max="5000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 83 -->
    <ScalarVariable name="model.thorax.quality_factor" valueReference="82" description="Model of the wing drive (model.drive = 2): the WingActuator's thorax.quality_factor. Quality factor of the wing-thorax structure without the air (Fearing's MFI actuators: 19-22)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.5" max="1000.0" start="20.0"/>
    </ScalarVariable>
    <!-- 84 -->
    <ScalarVariable name="model.thorax.aero_damping" valueReference="83" description="Model of the wing drive (model.drive = 2): the WingActuator's thorax.aero_damping. Quadratic aerodynamic damping of the stroke, torque = b phi_dot |phi_dot|, the air of the electromechanical model without air_coupling (default: 1/2 rho C_D c R^4 r3^3 of the MFI wing, C_D = 1.7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2" min="0.0" max="1.0" start="9.677115360000001e-12"/>
    </ScalarVariable>
    <!-- 85 -->
    <ScalarVariable name="model.actuator.blocking_force" valueReference="84" description="Model of the wing drive (model.drive = 2): the WingActuator's actuator.blocking_force. Piezo actuator blocking force at the maximum voltage (Fearing's MFI bimorphs: 43 mN)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" min="1e-06" max="100.0" start="0.043"/>
    </ScalarVariable>
    <!-- 86 -->
    <ScalarVariable name="model.actuator.stiffness" valueReference="85" description="Model of the wing drive (model.drive = 2): the WingActuator's actuator.stiffness. Piezo actuator stiffness (Fearing's MFI bimorphs: 122 N/m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" min="0.001" max="10000000.0" start="122.0"/>
    </ScalarVariable>
    <!-- 87 -->
    <ScalarVariable name="model.actuator.max_voltage" valueReference="86" description="Model of the wing drive (model.drive = 2): the WingActuator's actuator.max_voltage. Drive voltage limit; the blocking force is given at this voltage (150 V). A command whose steady wingbeat needs more is flown with its offset and split cycle scaled down (asymmetry_scale), one warning per episode" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1.0" max="10000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 88 -->
    <ScalarVariable name="model.actuator.capacitance" valueReference="87" description="Model of the wing drive (model.drive = 2): the WingActuator's actuator.capacitance. Piezo actuator capacitance (assumption: 10 nF)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="F" min="0.0" max="0.001" start="1e-08"/>
    </ScalarVariable>
    <!-- 89 -->
    <ScalarVariable name="model.transmission.ratio" valueReference="88" description="Model of the wing drive (model.drive = 2): the WingActuator's transmission.ratio. Stroke angle per actuator displacement of the four-bar and slider-crank (1000 rad/m: a 1 mm output link)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" min="1.0" max="10000000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- 90 -->
    <ScalarVariable name="model.actuator.available" valueReference="89" description="Model of the wing drive: the WingActuator's actuator.available (model.drive = 2 is refused without one)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 91 -->
    <ScalarVariable name="model.head_pitch" valueReference="90" description="The controller's model of the insect: the pitch of its eyes' frame relative to the body (OpticFlow's head.pitch), which with the estimated body pitch tilts the ventral eye's view for the height reading" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="-1.5707963267948966" max="1.5707963267948966" start="0.0"/>
    </ScalarVariable>
    <!-- 92 -->
    <ScalarVariable name="ground.enabled" valueReference="91" description="Hover: correct the estimated velocity toward the ground speed and climb rate read from the ventral eye's two rows over the plaid floor (the detectors' mean response inverted on the model of floor.* and eye.*), so the position held is the integrated image motion of the ground (translational optic flow, as bees and flies hold station); false keeps the inertial estimate alone" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 93 -->
    <ScalarVariable name="ventral_eye.across.response" valueReference="92" description="Summed EMD output of the ventral eye's across row (image motion of the floor, left to right positive), for the hover's position hold" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 94 -->
    <ScalarVariable name="ventral_eye.contraction" valueReference="93" description="The ventral rows' front and left halves less their back and right halves (positive when the floor's image contracts: climbing), for the hover's height hold" causality="input" variability="continuous">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 95 -->
    <ScalarVariable name="floor.height" valueReference="94" description="The controller's model of the scene: the floor's height (world z), whose distance below the estimate scales the image motion to a ground speed (OpticFlow's floor.height)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-100.0" max="100.0" start="-0.05"/>
    </ScalarVariable>
    <!-- 96 -->
    <ScalarVariable name="floor.grating.period" valueReference="95" description="The controller's model of the scene: the floor's stripe period (OpticFlow's grating.period; sine stripes crossed as a plaid)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1e-05" max="100.0" start="0.02"/>
    </ScalarVariable>
    <!-- 97 -->
    <ScalarVariable name="floor.grating.contrast" valueReference="96" description="The controller's model of the scene: the floor's Michelson contrast (OpticFlow's grating.contrast)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="1.0"/>
    </ScalarVariable>
    <!-- 98 -->
    <ScalarVariable name="floor.grating.mean_luminance" valueReference="97" description="The controller's model of the scene: the floor's mean luminance (OpticFlow's grating.mean_luminance)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1000000.0" start="1.0"/>
    </ScalarVariable>
    <!-- 99 -->
    <ScalarVariable name="eye.detectors" valueReference="98" description="The controller's model of its eyes: detectors per ventral row (OpticFlow's eye.detectors)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="500" start="20"/>
    </ScalarVariable>
    <!-- 100 -->
    <ScalarVariable name="eye.spacing" valueReference="99" description="The controller's model of its eyes: angle between neighbouring receptors (OpticFlow's eye.spacing)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0001" max="0.5" start="0.026179938779914945"/>
    </ScalarVariable>
    <!-- 101 -->
    <ScalarVariable name="eye.acceptance" valueReference="100" description="The controller's model of its eyes: full width at half maximum of each receptor's acceptance (OpticFlow's eye.acceptance)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" min="0.0" max="0.5" start="0.026179938779914945"/>
    </ScalarVariable>
    <!-- 102 -->
    <ScalarVariable name="eye.delay" valueReference="101" description="The controller's model of its eyes: time constant of the detectors' delay (OpticFlow's delay.time_constant)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-05" max="10.0" start="0.035"/>
    </ScalarVariable>
    <!-- 103 -->
    <ScalarVariable name="model.head_stabilization_time" valueReference="102" description="The controller's model of the insect: the time constant of its gaze stabilisation (OpticFlow's head.stabilization_time), through which the eyes follow the body's rotation, whose image motion the hover's ground speed reading takes out" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.1"/>
    </ScalarVariable>
    <!-- 104 -->
    <ScalarVariable name="policy.offset.attitude.roll" valueReference="103" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated roll at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 105 -->
    <ScalarVariable name="policy.offset.attitude.pitch" valueReference="104" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated pitch at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 106 -->
    <ScalarVariable name="policy.offset.attitude.yaw" valueReference="105" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated yaw less the reference yaw at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 107 -->
    <ScalarVariable name="policy.offset.rate.x" valueReference="106" description="Linear-policy law (law 3): the value of the wingbeat's mean gyro reading, body x at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 108 -->
    <ScalarVariable name="policy.offset.rate.y" valueReference="107" description="Linear-policy law (law 3): the value of the wingbeat's mean gyro reading, body y at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 109 -->
    <ScalarVariable name="policy.offset.rate.z" valueReference="108" description="Linear-policy law (law 3): the value of the wingbeat's mean gyro reading, body z at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 110 -->
    <ScalarVariable name="policy.offset.velocity.x" valueReference="109" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated velocity, world x at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 111 -->
    <ScalarVariable name="policy.offset.velocity.y" valueReference="110" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated velocity, world y at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 112 -->
    <ScalarVariable name="policy.offset.velocity.z" valueReference="111" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated velocity, world z at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 113 -->
    <ScalarVariable name="policy.offset.position.x" valueReference="112" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated position less the reference, world x at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 114 -->
    <ScalarVariable name="policy.offset.position.y" valueReference="113" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated position less the reference, world y at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 115 -->
    <ScalarVariable name="policy.offset.position.z" valueReference="114" description="Linear-policy law (law 3): the value of the wingbeat's mean estimated position less the reference, world z at which the policy commands the trim" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 116 -->
    <ScalarVariable name="policy.gain.amplitude.attitude.roll" valueReference="115" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated roll (row amplitude, column attitude.roll of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 117 -->
    <ScalarVariable name="policy.gain.amplitude.attitude.pitch" valueReference="116" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated pitch (row amplitude, column attitude.pitch of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 118 -->
    <ScalarVariable name="policy.gain.amplitude.attitude.yaw" valueReference="117" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated yaw less the reference yaw (row amplitude, column attitude.yaw of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 119 -->
    <ScalarVariable name="policy.gain.amplitude.rate.x" valueReference="118" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean gyro reading, body x (row amplitude, column rate.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 120 -->
    <ScalarVariable name="policy.gain.amplitude.rate.y" valueReference="119" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean gyro reading, body y (row amplitude, column rate.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 121 -->
    <ScalarVariable name="policy.gain.amplitude.rate.z" valueReference="120" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean gyro reading, body z (row amplitude, column rate.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 122 -->
    <ScalarVariable name="policy.gain.amplitude.velocity.x" valueReference="121" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated velocity, world x (row amplitude, column velocity.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 123 -->
    <ScalarVariable name="policy.gain.amplitude.velocity.y" valueReference="122" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated velocity, world y (row amplitude, column velocity.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 124 -->
    <ScalarVariable name="policy.gain.amplitude.velocity.z" valueReference="123" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated velocity, world z (row amplitude, column velocity.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 125 -->
    <ScalarVariable name="policy.gain.amplitude.position.x" valueReference="124" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated position less the reference, world x (row amplitude, column position.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 126 -->
    <ScalarVariable name="policy.gain.amplitude.position.y" valueReference="125" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated position less the reference, world y (row amplitude, column position.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 127 -->
    <ScalarVariable name="policy.gain.amplitude.position.z" valueReference="126" description="Linear-policy law (law 3): the gain of the commanded stroke amplitude (both wings) on the wingbeat's mean estimated position less the reference, world z (row amplitude, column position.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 128 -->
    <ScalarVariable name="policy.gain.differential_amplitude.attitude.roll" valueReference="127" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated roll (row differential_amplitude, column attitude.roll of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 129 -->
    <ScalarVariable name="policy.gain.differential_amplitude.attitude.pitch" valueReference="128" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated pitch (row differential_amplitude, column attitude.pitch of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 130 -->
    <ScalarVariable name="policy.gain.differential_amplitude.attitude.yaw" valueReference="129" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated yaw less the reference yaw (row differential_amplitude, column attitude.yaw of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 131 -->
    <ScalarVariable name="policy.gain.differential_amplitude.rate.x" valueReference="130" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean gyro reading, body x (row differential_amplitude, column rate.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 132 -->
    <ScalarVariable name="policy.gain.differential_amplitude.rate.y" valueReference="131" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean gyro reading, body y (row differential_amplitude, column rate.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 133 -->
    <ScalarVariable name="policy.gain.differential_amplitude.rate.z" valueReference="132" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean gyro reading, body z (row differential_amplitude, column rate.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 134 -->
    <ScalarVariable name="policy.gain.differential_amplitude.velocity.x" valueReference="133" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated velocity, world x (row differential_amplitude, column velocity.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 135 -->
    <ScalarVariable name="policy.gain.differential_amplitude.velocity.y" valueReference="134" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated velocity, world y (row differential_amplitude, column velocity.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 136 -->
    <ScalarVariable name="policy.gain.differential_amplitude.velocity.z" valueReference="135" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated velocity, world z (row differential_amplitude, column velocity.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 137 -->
    <ScalarVariable name="policy.gain.differential_amplitude.position.x" valueReference="136" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated position less the reference, world x (row differential_amplitude, column position.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 138 -->
    <ScalarVariable name="policy.gain.differential_amplitude.position.y" valueReference="137" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated position less the reference, world y (row differential_amplitude, column position.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 139 -->
    <ScalarVariable name="policy.gain.differential_amplitude.position.z" valueReference="138" description="Linear-policy law (law 3): the gain of the commanded differential stroke amplitude (left minus right) on the wingbeat's mean estimated position less the reference, world z (row differential_amplitude, column position.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 140 -->
    <ScalarVariable name="policy.gain.offset.attitude.roll" valueReference="139" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated roll (row offset, column attitude.roll of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 141 -->
    <ScalarVariable name="policy.gain.offset.attitude.pitch" valueReference="140" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated pitch (row offset, column attitude.pitch of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 142 -->
    <ScalarVariable name="policy.gain.offset.attitude.yaw" valueReference="141" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated yaw less the reference yaw (row offset, column attitude.yaw of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 143 -->
    <ScalarVariable name="policy.gain.offset.rate.x" valueReference="142" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean gyro reading, body x (row offset, column rate.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 144 -->
    <ScalarVariable name="policy.gain.offset.rate.y" valueReference="143" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean gyro reading, body y (row offset, column rate.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 145 -->
    <ScalarVariable name="policy.gain.offset.rate.z" valueReference="144" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean gyro reading, body z (row offset, column rate.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.0"/>
    </ScalarVariable>
    <!-- 146 -->
    <ScalarVariable name="policy.gain.offset.velocity.x" valueReference="145" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated velocity, world x (row offset, column velocity.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 147 -->
    <ScalarVariable name="policy.gain.offset.velocity.y" valueReference="146" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated velocity, world y (row offset, column velocity.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 148 -->
    <ScalarVariable name="policy.gain.offset.velocity.z" valueReference="147" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated velocity, world z (row offset, column velocity.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad.s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 149 -->
    <ScalarVariable name="policy.gain.offset.position.x" valueReference="148" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated position less the reference, world x (row offset, column position.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 150 -->
    <ScalarVariable name="policy.gain.offset.position.y" valueReference="149" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated position less the reference, world y (row offset, column position.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 151 -->
    <ScalarVariable name="policy.gain.offset.position.z" valueReference="150" description="Linear-policy law (law 3): the gain of the commanded stroke offset on the wingbeat's mean estimated position less the reference, world z (row offset, column position.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/m" start="0.0"/>
    </ScalarVariable>
    <!-- 152 -->
    <ScalarVariable name="policy.gain.split_cycle.attitude.roll" valueReference="151" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated roll (row split_cycle, column attitude.roll of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 153 -->
    <ScalarVariable name="policy.gain.split_cycle.attitude.pitch" valueReference="152" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated pitch (row split_cycle, column attitude.pitch of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 154 -->
    <ScalarVariable name="policy.gain.split_cycle.attitude.yaw" valueReference="153" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated yaw less the reference yaw (row split_cycle, column attitude.yaw of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 155 -->
    <ScalarVariable name="policy.gain.split_cycle.rate.x" valueReference="154" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean gyro reading, body x (row split_cycle, column rate.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 156 -->
    <ScalarVariable name="policy.gain.split_cycle.rate.y" valueReference="155" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean gyro reading, body y (row split_cycle, column rate.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 157 -->
    <ScalarVariable name="policy.gain.split_cycle.rate.z" valueReference="156" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean gyro reading, body z (row split_cycle, column rate.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/rad" start="0.0"/>
    </ScalarVariable>
    <!-- 158 -->
    <ScalarVariable name="policy.gain.split_cycle.velocity.x" valueReference="157" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated velocity, world x (row split_cycle, column velocity.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 159 -->
    <ScalarVariable name="policy.gain.split_cycle.velocity.y" valueReference="158" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated velocity, world y (row split_cycle, column velocity.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 160 -->
    <ScalarVariable name="policy.gain.split_cycle.velocity.z" valueReference="159" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated velocity, world z (row split_cycle, column velocity.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s/m" start="0.0"/>
    </ScalarVariable>
    <!-- 161 -->
    <ScalarVariable name="policy.gain.split_cycle.position.x" valueReference="160" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated position less the reference, world x (row split_cycle, column position.x of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" start="0.0"/>
    </ScalarVariable>
    <!-- 162 -->
    <ScalarVariable name="policy.gain.split_cycle.position.y" valueReference="161" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated position less the reference, world y (row split_cycle, column position.y of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" start="0.0"/>
    </ScalarVariable>
    <!-- 163 -->
    <ScalarVariable name="policy.gain.split_cycle.position.z" valueReference="162" description="Linear-policy law (law 3): the gain of the commanded split cycle (left wing's; the right's is its negative) on the wingbeat's mean estimated position less the reference, world z (row split_cycle, column position.z of K)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/m" start="0.0"/>
    </ScalarVariable>
    <!-- 164 -->
    <ScalarVariable name="policy.bias.amplitude" valueReference="163" description="Linear-policy law (law 3): added to the trim's stroke amplitude (both wings)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 165 -->
    <ScalarVariable name="policy.bias.differential_amplitude" valueReference="164" description="Linear-policy law (law 3): added to the trim's differential stroke amplitude (left minus right)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 166 -->
    <ScalarVariable name="policy.bias.offset" valueReference="165" description="Linear-policy law (law 3): added to the trim's stroke offset" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 167 -->
    <ScalarVariable name="policy.bias.split_cycle" valueReference="166" description="Linear-policy law (law 3): added to the trim's split cycle (left wing's; the right's is its negative)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.0"/>
    </ScalarVariable>
    <!-- 168 -->
    <ScalarVariable name="policy.observation.attitude.roll" valueReference="167" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated roll" causality="output" variability="discrete" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 169 -->
    <ScalarVariable name="policy.observation.attitude.pitch" valueReference="168" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated pitch" causality="output" variability="discrete" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 170 -->
    <ScalarVariable name="policy.observation.attitude.yaw" valueReference="169" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated yaw less the reference yaw" causality="output" variability="discrete" initial="exact">
      <Real unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- 171 -->
    <ScalarVariable name="policy.observation.rate.x" valueReference="170" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean gyro reading, body x" causality="output" variability="discrete" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 172 -->
    <ScalarVariable name="policy.observation.rate.y" valueReference="171" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean gyro reading, body y" causality="output" variability="discrete" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 173 -->
    <ScalarVariable name="policy.observation.rate.z" valueReference="172" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean gyro reading, body z" causality="output" variability="discrete" initial="exact">
      <Real unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- 174 -->
    <ScalarVariable name="policy.observation.velocity.x" valueReference="173" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated velocity, world x" causality="output" variability="discrete" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 175 -->
    <ScalarVariable name="policy.observation.velocity.y" valueReference="174" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated velocity, world y" causality="output" variability="discrete" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 176 -->
    <ScalarVariable name="policy.observation.velocity.z" valueReference="175" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated velocity, world z" causality="output" variability="discrete" initial="exact">
      <Real unit="m/s" start="0.0"/>
    </ScalarVariable>
    <!-- 177 -->
    <ScalarVariable name="policy.observation.position.x" valueReference="176" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated position less the reference, world x" causality="output" variability="discrete" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 178 -->
    <ScalarVariable name="policy.observation.position.y" valueReference="177" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated position less the reference, world y" causality="output" variability="discrete" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
    <!-- 179 -->
    <ScalarVariable name="policy.observation.position.z" valueReference="178" description="The linear policy's observation (law 3's input, whatever the law): the last wingbeat's mean estimated position less the reference, world z" causality="output" variability="discrete" initial="exact">
      <Real unit="m" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="28" dependencies=""/>
      <Unknown index="29" dependencies=""/>
      <Unknown index="30" dependencies=""/>
      <Unknown index="31" dependencies=""/>
      <Unknown index="32" dependencies=""/>
      <Unknown index="33" dependencies=""/>
      <Unknown index="34" dependencies=""/>
      <Unknown index="35" dependencies=""/>
      <Unknown index="36" dependencies=""/>
      <Unknown index="37" dependencies=""/>
      <Unknown index="38" dependencies=""/>
      <Unknown index="39" dependencies="22"/>
      <Unknown index="40" dependencies="23"/>
      <Unknown index="41" dependencies="24"/>
      <Unknown index="42" dependencies=""/>
      <Unknown index="43" dependencies=""/>
      <Unknown index="44" dependencies=""/>
      <Unknown index="45" dependencies=""/>
      <Unknown index="168" dependencies=""/>
      <Unknown index="169" dependencies=""/>
      <Unknown index="170" dependencies=""/>
      <Unknown index="171" dependencies=""/>
      <Unknown index="172" dependencies=""/>
      <Unknown index="173" dependencies=""/>
      <Unknown index="174" dependencies=""/>
      <Unknown index="175" dependencies=""/>
      <Unknown index="176" dependencies=""/>
      <Unknown index="177" dependencies=""/>
      <Unknown index="178" dependencies=""/>
      <Unknown index="179" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="28" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="29" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="30" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="31" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="32" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="33" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="34" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="35" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="36" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="37" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="38" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="39" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="40" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="41" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="42" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="43" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="44" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
      <Unknown index="45" dependencies="46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 67 68 69 70"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
