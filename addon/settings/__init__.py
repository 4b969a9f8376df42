"""What Pathglide keeps in a .blend file and in Blender's configuration: each object's
settings and bake record, their conversion to bake options, and user presets."""
