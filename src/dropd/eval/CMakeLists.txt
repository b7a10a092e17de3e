# Layer 'eval': sources are added as the layer is built.
