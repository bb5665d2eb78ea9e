"""Runs an SSP package through fmpy's own SSP runner (fmpy.ssp.simulation.simulate_ssp) at the
SSD's step.

    python fmpy_ssp.py PACKAGE.ssp STOP_TIME COLUMNS [--bound] [--initialise-connected]

prints, per row, the time at the end of the row's step and COLUMNS (component.connector names;
fmpy records only the connectors the SSD declares). simulate_ssp ignores the SSD's parameter
bindings, so every unit runs on its start values; `--bound` passes the package's bound parameter
sets through simulate_ssp's `parameter_set=` argument instead (names prefixed with the
component, as that argument wants them). simulate_ssp initialises each unit alone, on its inputs'
start values (the wing drive takes up its first wingbeat's commands from its own start values,
not the controller's), and starts every connector at 0, so over the first step every unit's
inputs are 0 (the body feels gravity alone, the controller reads no specific force);
`--initialise-connected` initialises the units with the connections exchanged and starts the
steps from the outputs after the initialisation, as libcosim and the project's master do.
"""
import re
import sys
import zipfile

import fmpy.ssp.simulation as simulation
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssv


def bound_parameters(ssp):
    """Every component's bound parameter set, as one set of `component.variable` names."""
    ssd = zipfile.ZipFile(ssp).read('SystemStructure.ssd').decode()
    parameters = []
    for component, body in re.findall(r'<ssd:Component name="([^"]+)".*?>(.*?)</ssd:Component>', ssd, re.S):
        for source in re.findall(r'<ssd:ParameterBinding[^>]*source="([^"]+)"', body):
            for p in read_ssv(ssp, resource=source).parameters:
                # fmpy sets a Boolean to `value != 0.0`: the text "false" would read as true
                value = p.value == 'true' if p.type == 'Boolean' else p.value
                parameters.append(Parameter(name=f'{component}.{p.name}', type=p.type, value=value))
    return ParameterSet(parameters=parameters)


def initialise_connected(passes=4):
    """The units initialised together, the connections exchanged in initialisation mode (outputs
    read, carried, set as inputs: a few passes, each carrying the values one link further),
    before simulate_ssp's first step; then every connection carries its output's value after the
    initialisation. simulate_ssp looks its helpers up in its module: they are wrapped."""
    seen = {}
    for name in ('find_components', 'get_connections'):
        def wrapped(*args, _f=getattr(simulation, name), _name=name):
            seen[_name] = _f(*args)
            return seen[_name]
        setattr(simulation, name, wrapped)
    instantiate, do_step = simulation.instantiate_fmu, simulation.do_step

    fmu2 = simulation.FMU2Slave
    exit_initialisation = fmu2.exitInitializationMode

    def instantiate_in_initialisation(component, *args, **kwargs):
        # left in initialisation mode until the connections are exchanged
        fmu2.exitInitializationMode = lambda self: None
        try:
            instantiate(component, *args, **kwargs)
        finally:
            fmu2.exitInitializationMode = exit_initialisation

    def carry(inputs):
        for c in seen['find_components']:
            for connector in c.connectors:
                if connector.kind == 'output':
                    connector.value = simulation.get_value(c, connector.name)
        for start, end in seen['get_connections']:
            end.value = start.value
        if inputs:
            for c in seen['find_components']:
                for connector in c.connectors:
                    if connector.kind == 'input':
                        simulation.set_value(c, connector.name, connector.value)

    def first_initialised(component, time, step_size):
        if 'started' not in seen:
            seen['started'] = True
            for _ in range(passes):
                carry(inputs=True)
            for c in seen['find_components']:
                exit_initialisation(c.fmu)
            carry(inputs=False)
        do_step(component, time, step_size)
    simulation.instantiate_fmu = instantiate_in_initialisation
    simulation.do_step = first_initialised


if __name__ == '__main__':
    ssp, stop, columns = sys.argv[1], float(sys.argv[2]), sys.argv[3].split(',')
    ssd = zipfile.ZipFile(ssp).read('SystemStructure.ssd').decode()
    step = float(re.search(r'baseStepSize="([^"]+)"', ssd).group(1))
    parameter_set = bound_parameters(ssp) if '--bound' in sys.argv[4:] else None
    if '--initialise-connected' in sys.argv[4:]:
        initialise_connected()
    result = simulate_ssp(ssp, stop_time=stop, step_size=step, parameter_set=parameter_set)
    # fmpy labels each row with the start of its step; the values are those at its end
    for row in result:
        print(' '.join(repr(float(x)) for x in [row['time'] + step] + [row[c] for c in columns]))
