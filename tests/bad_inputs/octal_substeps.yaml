# expect: wbc: error: {file}:4: control.substeps: 010 is a YAML 1.1 octal number, read as 8; write the number you mean in decimal, or quote it ('010') for a text
robot: exo12
duration: 1.0
control: {substeps: 010}
