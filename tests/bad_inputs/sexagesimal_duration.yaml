# expect: wbc: error: {file}:3: duration: 1:00 is a YAML 1.1 base-60 (sexagesimal) number, read as 60; write the number you mean in decimal, or quote it ('1:00') for a text
robot: exo12
duration: 1:00
