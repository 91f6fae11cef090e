# expect: wbc: error: {file}:5: pushes[0].start: 0:0.5 is a YAML 1.1 base-60 (sexagesimal) number, read as 0.5; write the number you mean in decimal, or quote it ('0:0.5') for a text
robot: exo12
duration: 1.0
pushes:
  - {body: pelvis, force: [50, 0, 0], start: 0:0.5, duration: 0.1}
