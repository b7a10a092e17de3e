# Layer 'sim': sources are added as the layer is built.
