# Layer 'frontend': sources are added as the layer is built.
