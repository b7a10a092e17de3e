camera: {preset: tum_fr2}
