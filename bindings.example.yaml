# Key and joystick bindings for `huntgather drive` (merged over the defaults).
# Keys are pygame key names: "up", "w", "space", "left shift", "f1", "1", ...
# Drive keys map to teacher commands: forward, left, right, stop, reverse.
# Mode keys and joystick buttons map to actions: teach, watch, toggle-mode, takeover (held),
# pause, reset, speed-0.25, speed-1, speed-4, save, new-round, undo, screenshot, view, keys,
# help, quit.
# A key bound here is taken out of the other table's defaults; null unbinds a default key.
keys: graded       # graded: held keys ramp the wheels; plain: each key one of the five commands
drive:
  i: forward
  j: left
  l: right
  k: reverse
  s: null          # S no longer reverses
mode:
  m: toggle-mode
  tab: takeover    # hold Tab to take over, besides Shift
joystick:
  dead_zone: 0.15  # radial; the stick always gives graded wheel targets
  forward_axis: 1  # pushing the stick up (negative) drives forward
  turn_axis: 0
  buttons:
    4: save
    5: help
