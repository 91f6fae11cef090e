# expect: wbc: error: {file}:2: expected a mapping of keys at top level (key: value lines), got the text 'stand and push'
stand and push
