This is not a URDF: plain text, not XML.
