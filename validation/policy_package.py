"""Writes a hover package flown by a linear policy: the hover system with a parameter set's
controller parameters overridden by a policy's (law 3 and its gains, offsets and biases, an SSV as
validation/ars_hover.py writes it), and the gust off, so any SSP host (the project's master, fmpy,
libcosim, OMSimulator) flies the policy with the set's own bindings.

    python validation/policy_package.py POLICY.ssv OUT.ssp [--parameter-set MFI] [--package hover.ssp]
"""

import argparse
import os
import re
import zipfile

HERE = os.path.dirname(os.path.abspath(__file__))
PARAMETER = re.compile(r'\s*<ssv:Parameter name="([^"]+)">.*?</ssv:Parameter>')
MAPPING = re.compile(r'<ssm:MappingEntry source="([^"]+)" target="([^"]+)"/>')


def merged(ssv, overrides):
    """The SSV text `ssv` with the parameters of `overrides` (SSV text, or its parameters' lines)
    in place of its own."""
    lines = [m.group(0) for m in PARAMETER.finditer(overrides)]
    names = {PARAMETER.match(line).group(1) for line in lines}
    kept = PARAMETER.sub(lambda m: "" if m.group(1) in names else m.group(0), ssv)
    return kept.replace("  </ssv:Parameters>", "".join(lines) + "\n  </ssv:Parameters>")


def as_facts(overrides, ssm, component="controller"):
    """The parameters of `overrides` (SSV text, `component`'s names) that a fact of the mapping
    `ssm` also sets, renamed to their facts: the system's facts are bound over the components'
    own sets (SSP: the outer binding wins), so `control.law` would set `controller.law` back."""
    fact_of = {target: source for source, target in MAPPING.findall(ssm)}
    lines = []
    for m in PARAMETER.finditer(overrides):
        fact = fact_of.get(f"{component}.{m.group(1)}")
        if fact is not None:
            lines.append(m.group(0).replace(f'name="{m.group(1)}"', f'name="{fact}"', 1))
    return "".join(lines)


def hover_package():
    """The hover package: the build tree's (`target/ssp`), else the installed wheel's."""
    package = os.path.join(HERE, "..", "target", "ssp", "hover.ssp")
    if os.path.exists(package):
        return package
    try:
        import vifs
    except ImportError:
        raise SystemExit(f"no {package}: package the units first (target/release/vifs package), install the "
                         "vifs wheel, or give --package")
    return vifs.ssp_path("hover")


def write(policy, out, parameter_set="MFI", package=None):
    package = package or hover_package()
    with open(policy) as f:
        overrides = f.read()
    calm = '<ssv:Parameter name="gust.peak"><ssv:Real value="0.0"/></ssv:Parameter>'
    with zipfile.ZipFile(package) as source, zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as target:
        names = source.namelist()
        if f"resources/{parameter_set}/controller.ssv" not in names:
            raise SystemExit(f"{package} has no parameter set {parameter_set}")
        ssd = source.read("SystemStructure.ssd").decode()
        # the set's bindings for every component (the SSD binds the first set it carries)
        first = re.search(r'resources/([^/]+)/facts\.ssv', ssd).group(1)
        ssd = ssd.replace(f"resources/{first}/", f"resources/{parameter_set}/")
        ssm = source.read("resources/facts.ssm").decode()
        facts = as_facts(overrides, ssm) + as_facts(calm, ssm, "wind")
        for name in names:
            data = source.read(name)
            if name == "SystemStructure.ssd":
                data = ssd.encode()
            elif name == f"resources/{parameter_set}/controller.ssv":
                data = merged(data.decode(), overrides).encode()
            elif name == f"resources/{parameter_set}/facts.ssv":
                data = merged(data.decode(), facts).encode()
            elif name == f"resources/{parameter_set}/wind.ssv":
                data = merged(data.decode(), calm).encode()
            target.writestr(name, data)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("policy")
    parser.add_argument("out")
    parser.add_argument("--parameter-set", default="MFI")
    parser.add_argument("--package")
    args = parser.parse_args()
    write(args.policy, args.out, args.parameter_set, args.package)


if __name__ == "__main__":
    main()
