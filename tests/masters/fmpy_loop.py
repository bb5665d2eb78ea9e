"""Runs an SSP package with fmpy's FMU2Slave in a Gauss-Seidel loop in the SSD's order (as
`vifs simulate` does), applying the package's parameter bindings.

    python fmpy_loop.py PACKAGE.ssp STOP_TIME COLUMNS   prints COLUMNS at every step
    python fmpy_loop.py PACKAGE.ssp STOP_TIME --time    prints the seconds the stepping took
"""
import time
import sys, zipfile, tempfile, os, xml.etree.ElementTree as ET
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave
ssp, stop = sys.argv[1], float(sys.argv[2])
timing = sys.argv[3] == '--time'
columns = [] if timing else sys.argv[3].split(',')
ns = {'ssd': 'http://ssp-standard.org/SSP1/SystemStructureDescription', 'ssv': 'http://ssp-standard.org/SSP1/SystemStructureParameterValues'}
tmp = tempfile.mkdtemp()
zipfile.ZipFile(ssp).extractall(tmp)
root = ET.parse(os.path.join(tmp, 'SystemStructure.ssd')).getroot()
step = float(root.find('.//{*}FixedStepAlgorithm').get('baseStepSize'))
units = {}
order = []
for c in root.iter('{%s}Component' % ns['ssd']):
    name, path = c.get('name'), os.path.join(tmp, c.get('source'))
    md = read_model_description(path)
    vr = {v.name: (v.valueReference, v.type) for v in md.modelVariables}
    s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    s.instantiate()
    for b in c.iter('{%s}ParameterBinding' % ns['ssd']):
        for p in ET.parse(os.path.join(tmp, b.get('source'))).getroot().iter('{%s}Parameter' % ns['ssv']):
            value = p[0]
            ref, kind = vr[p.get('name')]
            text = value.get('value')
            if kind == 'Real': s.setReal([ref], [float(text)])
            elif kind == 'Integer': s.setInteger([ref], [int(text)])
            elif kind == 'Boolean': s.setBoolean([ref], [text == 'true'])
    s.setupExperiment(startTime=0.0, stopTime=stop)
    s.enterInitializationMode()
    units[name] = (s, vr)
    order.append(name)
for name in order:
    units[name][0].exitInitializationMode()
links = [(k.get('startElement'), k.get('startConnector'), k.get('endElement'), k.get('endConnector')) for k in root.iter('{%s}Connection' % ns['ssd'])]
n = int(round(stop / step))
started = time.perf_counter()
for k in range(n + 1):
    t = k * step
    for name in order:  # Gauss-Seidel in the SSD's order, like vifs simulate
        for a, ac, b, bc in links:
            if b == name:
                units[b][0].setReal([units[b][1][bc][0]], units[a][0].getReal([units[a][1][ac][0]]))
    row = []
    for col in columns:
        comp, var = col.split('.', 1)
        row += units[comp][0].getReal([units[comp][1][var][0]])
    if not timing:
        print(' '.join(repr(x) for x in row))
    if k < n:
        for name in order:
            units[name][0].doStep(t, step)
if timing:
    print(time.perf_counter() - started)
