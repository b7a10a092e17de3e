camera: {preset: tum_fr1}
masking: {dynamic_classes: [p“Œn]}
