"""What Pathglide keeps in a .blend file and in Blender's configuration: each object's
settings, bake segments and record, their conversion to bake options, and user presets."""
