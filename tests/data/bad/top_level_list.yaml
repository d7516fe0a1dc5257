# expect: expected a map of scenario keys, found a list of 2 items
- 1
- 2
