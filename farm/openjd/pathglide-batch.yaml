# Open Job Description job template: bake every shot of a Pathglide shot list.
#
#   openjd check farm/openjd/pathglide-batch.yaml
#   openjd run farm/openjd/pathglide-batch.yaml -p ShotList=/show/shots.toml -p Pathglide=/usr/local/bin/pathglide
#
# Shots=-1 (the default) bakes the whole list in one task, Jobs at once; a range such as
# Shots=0-23 (`pathglide batch SHOTS.toml --range` prints the list's) makes one task per
# shot, so a farm spreads them over its machines and a failed shot fails its task only.
# Pathglide is the `pathglide` command of a Python with the bpy wheel, or a Blender
# executable with the Pathglide extension enabled (it is then run as
# `blender --background --command pathglide ...`). See docs/farm.md.
specificationVersion: jobtemplate-2023-09
name: "Pathglide batch: {{RawParam.ShotList}}"
description: Bake the shots of a Pathglide shot list, each in its own Blender process.
parameterDefinitions:
  - name: ShotList
    type: PATH
    objectType: FILE
    dataFlow: INOUT
    description: The shot list (TOML); its shots' paths are relative to its folder.
  - name: Pathglide
    type: STRING
    default: pathglide
    description: The pathglide command, or a Blender executable with the Pathglide extension.
  - name: Shots
    type: STRING
    default: "-1"
    description: "-1: every shot in one task; a range such as 0-23: one task per shot."
  - name: Jobs
    type: INT
    default: 2
    minValue: 1
    description: Shots baked at once within a task.
  - name: Timeout
    type: INT
    default: 3600
    minValue: 1
    description: Seconds a shot may take before it is stopped (it then fails alone).
  - name: SkipDone
    type: STRING
    default: "true"
    allowedValues: ["true", "false"]
    description: Skip shots whose output is newer than their input and spec (resume).
steps:
  - name: Bake
    parameterSpace:
      taskParameterDefinitions:
        - name: Shot
          type: INT
          range: "{{Param.Shots}}"
    script:
      actions:
        onRun:
          command: bash
          args: ["{{Task.File.Run}}"]
      embeddedFiles:
        - name: Run
          type: TEXT
          data: |
            #!/usr/bin/env bash
            set -euo pipefail
            tool='{{Param.Pathglide}}'
            flags=(batch '{{Param.ShotList}}' --shot '{{Task.Param.Shot}}' --jobs '{{Param.Jobs}}' --timeout '{{Param.Timeout}}')
            if [ '{{Param.SkipDone}}' = true ]; then flags+=(--skip-done); fi
            case "$(basename "$tool")" in
              blender*) exec "$tool" --background --command pathglide "${flags[@]}" ;;
              *) exec "$tool" "${flags[@]}" ;;
            esac
