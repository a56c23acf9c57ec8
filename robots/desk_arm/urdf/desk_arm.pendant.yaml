# Pendant sidecar for desk_arm.urdf: the link the readout, IK and workspace use as the tool.
tip: tool0
