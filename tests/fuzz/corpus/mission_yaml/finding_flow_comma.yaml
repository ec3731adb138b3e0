vehicle: {speed: 0.5},
