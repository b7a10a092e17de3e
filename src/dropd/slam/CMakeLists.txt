# Layer 'slam': sources are added as the layer is built.
