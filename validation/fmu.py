"""An FMU instance for the validation scripts: fmpy's FMU2Slave, instantiated, set up at t = 0 and
put into initialization mode, with its value references by name."""

import argparse
import os
import sys

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

HERE = os.path.dirname(os.path.abspath(__file__))


def script(doc, system):
    """A validation script's command line (`--out`, made) and the vifs command and the system's
    package it runs; exits with the commands that make them where they are missing."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--out", default=os.path.join(HERE, "..", "target", "validation"))
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    vifs = os.path.join(HERE, "..", "target", "release", "vifs")
    package = os.path.join(HERE, "..", "target", "ssp", f"{system}.ssp")
    if not (os.path.exists(vifs) and os.path.exists(package)):
        sys.exit("build and package first: cargo build --release -p vifs-cli && target/release/vifs package")
    return args.out, vifs, package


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


def _arguments(doc, add_input, missing):
    """Parses --out (created) beside the input argument `add_input` adds; exits if `missing(args)`
    names a missing file."""
    import argparse
    import sys

    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    add_input(parser)
    parser.add_argument("--out", default=os.path.join(HERE, "..", "target", "validation"))
    args = parser.parse_args()
    absent = missing(args)
    if absent:
        sys.exit(f"{absent} is missing: run `target/release/vifs package` first")
    os.makedirs(args.out, exist_ok=True)
    return args


def aerodynamics_arguments(doc):
    """Command-line arguments of a script that drives the Aerodynamics FMU: --fmu and --out (created)."""
    default = os.path.join(HERE, "..", "target", "fmu", "Aerodynamics.fmu")
    return _arguments(
        doc,
        lambda p: p.add_argument("--fmu", default=default),
        lambda args: None if os.path.exists(args.fmu) else args.fmu,
    )


def fmus_arguments(doc, needed):
    """Command-line arguments of a script that drives several packaged FMUs: --fmus (the folder,
    which must hold `needed`) and --out (created)."""

    def missing(args):
        path = os.path.join(args.fmus, needed)
        return None if os.path.exists(path) else path

    default = os.path.join(HERE, "..", "target", "fmu")
    return _arguments(doc, lambda p: p.add_argument("--fmus", default=default), missing)
