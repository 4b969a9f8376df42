"""Reading the scene (and making new curves in it): paths, transforms, keys, measured points."""
