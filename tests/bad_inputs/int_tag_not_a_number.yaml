# expect: wbc: error: {file}:4: control.substeps: cannot read 'four' as !!int
robot: exo12
duration: 1.0
control: {substeps: !!int four}
