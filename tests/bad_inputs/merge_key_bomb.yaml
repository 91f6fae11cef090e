# expect: wbc: error: {file}:7: holds more than 10000 values once its aliases are expanded
robot: exo12
duration: 1.0
m0: &m0 {a: 1, b: 2, c: 3, d: 4, e: 5, f: 6, g: 7, h: 8, i: 9}
m1: &m1 {<<: [*m0, *m0, *m0, *m0, *m0, *m0, *m0, *m0, *m0]}
m2: &m2 {<<: [*m1, *m1, *m1, *m1, *m1, *m1, *m1, *m1, *m1]}
m3: &m3 {<<: [*m2, *m2, *m2, *m2, *m2, *m2, *m2, *m2, *m2]}
m4: &m4 {<<: [*m3, *m3, *m3, *m3, *m3, *m3, *m3, *m3, *m3]}
m5: &m5 {<<: [*m4, *m4, *m4, *m4, *m4, *m4, *m4, *m4, *m4]}
m6: &m6 {<<: [*m5, *m5, *m5, *m5, *m5, *m5, *m5, *m5, *m5]}
m7: &m7 {<<: [*m6, *m6, *m6, *m6, *m6, *m6, *m6, *m6, *m6]}
m8: &m8 {<<: [*m7, *m7, *m7, *m7, *m7, *m7, *m7, *m7, *m7]}
