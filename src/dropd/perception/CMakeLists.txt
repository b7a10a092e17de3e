# Layer 'perception': sources are added as the layer is built.
