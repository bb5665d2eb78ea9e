"""An FMU instance for the validation scripts: fmpy's FMU2Slave, instantiated, set up at t = 0 and
put into initialization mode, with its value references by name."""

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave


class Unit:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.start = {v.name: float(v.start) for v in self.md.modelVariables if v.start is not None and v.type == "Real"}
        self.slave = FMU2Slave(guid=self.md.guid, unzipDirectory=extract(path), modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.slave.instantiate()
        self.slave.setupExperiment(startTime=0.0)
        self.slave.enterInitializationMode()

    def refs(self, names):
        return [self.vr[n] for n in names]

    def set(self, values):
        """Sets parameters or inputs by name: booleans, integers and reals."""
        for name, value in values.items():
            if isinstance(value, bool):
                self.slave.setBoolean([self.vr[name]], [value])
            elif isinstance(value, int):
                self.slave.setInteger([self.vr[name]], [value])
            else:
                self.slave.setReal([self.vr[name]], [value])

    def close(self):
        self.slave.terminate()
        self.slave.freeInstance()


def aerodynamics_arguments(doc):
    """Command-line arguments of a script that drives the Aerodynamics FMU: --fmu and --out (created)."""
    import argparse
    import os
    import sys

    here = os.path.dirname(os.path.abspath(__file__))
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--fmu", default=os.path.join(here, "..", "target", "fmu", "Aerodynamics.fmu"))
    parser.add_argument("--out", default=os.path.join(here, "..", "target", "validation"))
    args = parser.parse_args()
    if not os.path.exists(args.fmu):
        sys.exit(f"{args.fmu} is missing: run `target/release/vifs package` first")
    os.makedirs(args.out, exist_ok=True)
    return args
