"""The GUID rule of crates/modeldescription (derived_guid) written again with Python's own XML
parser and hashlib, to check the GUIDs of the packaged FMUs independently: the SHA-256 of each
element (name, attributes sorted by name, the root's guid left out), its text and its end, each
item a tag byte, a little-endian u64 length and the UTF-8 bytes; the first 16 bytes as an
RFC 9562 version 8 UUID. Prints one derived GUID per FMU given."""
import hashlib
import struct
import sys
import xml.etree.ElementTree as ET
import zipfile


def derived_guid(xml):
    h = hashlib.sha256()

    def put(tag, text):
        b = text.encode()
        h.update(tag + struct.pack("<Q", len(b)) + b)

    depth = 0
    for event, element in ET.iterparse(xml, events=("start", "end")):
        if event == "start":
            put(b"<", element.tag)
            for key in sorted(element.attrib):
                if not (depth == 0 and key == "guid"):
                    put(b"k", key)
                    put(b"v", element.attrib[key])
            depth += 1
            if element.text and element.text.strip():
                put(b"t", element.text.strip())
        else:
            depth -= 1
            put(b">", "")
            if element.tail and element.tail.strip():
                put(b"t", element.tail.strip())
    b = bytearray(h.digest()[:16])
    b[6] = (b[6] & 0x0F) | 0x80
    b[8] = (b[8] & 0x3F) | 0x80
    x = b.hex()
    return "{%s-%s-%s-%s-%s}" % (x[:8], x[8:12], x[12:16], x[16:20], x[20:])


for path in sys.argv[1:]:
    with zipfile.ZipFile(path) as fmu, fmu.open("modelDescription.xml") as xml:
        print(derived_guid(xml))
