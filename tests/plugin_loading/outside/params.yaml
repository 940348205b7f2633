controller: test.straight
turn: 0.3
