# expect: wbc: error: {file}:36: lists and mappings nested more than 32 levels deep
robot: exo12
duration: 1.0
level:
  level:
    level:
      level:
        level:
          level:
            level:
              level:
                level:
                  level:
                    level:
                      level:
                        level:
                          level:
                            level:
                              level:
                                level:
                                  level:
                                    level:
                                      level:
                                        level:
                                          level:
                                            level:
                                              level:
                                                level:
                                                  level:
                                                    level:
                                                      level:
                                                        level:
                                                          level:
                                                            level:
                                                              level:
                                                                level:
                                                                  level:
                                                                    level:
                                                                      level:
                                                                        level:
                                                                          level:
                                                                            level:
                                                                              level:
                                                                                x: 1
