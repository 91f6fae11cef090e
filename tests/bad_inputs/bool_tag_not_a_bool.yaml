# expect: wbc: error: {file}:4: controller.gravity_compensation: cannot read 'maybe' as !!bool
robot: exo12
duration: 1.0
controller: {gravity_compensation: !!bool maybe}
