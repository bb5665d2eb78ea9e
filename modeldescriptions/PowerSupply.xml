<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PowerSupply" guid="{9abc6ad4-1695-80ff-b2fd-ec4078db58b7}"
  description="PowerSupply: a solar sheet at the base of the body charging a capacitor, which feeds the wing drive's bus through a fixed-ratio converter"
  author="VIFS-FMI developers" version="0.1.0" license="MIT OR Apache-2.0" generationTool="VIFS-FMI (hand-written modelDescription)"
  variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PowerSupply" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="F"><BaseUnit kg="-1" m="-2" s="4" A="2"/></Unit>
    <Unit name="J"><BaseUnit kg="1" m="2" s="-2"/><DisplayUnit name="mJ" factor="1000.0"/></Unit>
    <Unit name="Ohm"><BaseUnit kg="1" m="2" s="-3" A="-2"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="W"><BaseUnit kg="1" m="2" s="-3"/><DisplayUnit name="mW" factor="1000.0"/></Unit>
    <Unit name="W/m2"><BaseUnit kg="1" s="-3"/></Unit>
    <Unit name="m2"><BaseUnit m="2"/><DisplayUnit name="cm2" factor="10000.0"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="State-machine transitions and other events"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="0.5" stepSize="0.0001"/>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="bus.voltage" valueReference="0" description="The drive's bus voltage, the most it can apply: bus.voltage_max times the store's voltage over store.voltage_max (the converter's fixed ratio)" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="store.voltage" valueReference="1" description="The store's voltage" causality="output" variability="continuous">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="store.energy" valueReference="2" description="Energy in the store, C v^2 / 2" causality="output" variability="continuous">
      <Real unit="J"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="store.state_of_charge" valueReference="3" description="Energy in the store over its energy full" causality="output" variability="continuous">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="sheet.power" valueReference="4" description="Electrical power of the solar sheet, mean over the last step (0 before the first)" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="store.charging_power" valueReference="5" description="Power into the store, mean over the last step (negative: the store supplies the drive); its leakage aside" causality="output" variability="continuous">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="light" valueReference="6" description="Light on the sheet as a fraction of full light (sheet.irradiance), held over each step" causality="input" variability="continuous">
      <Real unit="1" min="0.0" max="10.0" start="1.0"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="power" valueReference="7" description="Electrical power the wing drive draws from the bus (WingActuator's power; negative: it returns power), held over each step" causality="input" variability="continuous">
      <Real unit="W" min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="sheet.area" valueReference="8" description="Area of the solar sheet" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" min="0.0" max="1.0" start="4e-05"/>
    </ScalarVariable>
    <!-- 10 -->
    <ScalarVariable name="sheet.irradiance" valueReference="9" description="Irradiance at full light (the standard test irradiance of solar cells)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W/m2" min="0.0" max="10000.0" start="1000.0"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="sheet.efficiency" valueReference="10" description="Electrical over incident power of the sheet (0.2 at 1000 W/m2: the seed's 20 mW per cm2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0" max="1.0" start="0.2"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="converter.efficiency" valueReference="11" description="Efficiency of the converter between the store and the bus, each way" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.001" max="1.0" start="0.8"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="bus.voltage_max" valueReference="12" description="Bus voltage at a full store (the drive's actuator.max_voltage: a full store lets the drive apply all of it)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.0" max="10000.0" start="150.0"/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="store.capacitance" valueReference="13" description="Capacitance of the store" causality="parameter" variability="fixed" initial="exact">
      <Real unit="F" min="1e-12" max="1000000.0" start="0.01"/>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="store.voltage_max" valueReference="14" description="Voltage of the full store (charging stops there: the sheet's surplus is shunted)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="1e-06" max="10000.0" start="3.0"/>
    </ScalarVariable>
    <!-- 16 -->
    <ScalarVariable name="store.voltage_initial" valueReference="15" description="Voltage of the store at the start, at most store.voltage_max" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V" min="0.0" max="10000.0" start="3.0"/>
    </ScalarVariable>
    <!-- 17 -->
    <ScalarVariable name="store.leakage_resistance" valueReference="16" description="Leakage resistance across the store (its self-discharge)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Ohm" min="1e-06" max="1e+300" start="1000000.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1" dependencies="9 10 11 12 13 14 15 16 17"/>
      <Unknown index="2" dependencies="9 10 11 12 13 14 15 16 17"/>
      <Unknown index="3" dependencies="9 10 11 12 13 14 15 16 17"/>
      <Unknown index="4" dependencies="9 10 11 12 13 14 15 16 17"/>
      <Unknown index="5" dependencies="9 10 11 12 13 14 15 16 17"/>
      <Unknown index="6" dependencies="9 10 11 12 13 14 15 16 17"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
