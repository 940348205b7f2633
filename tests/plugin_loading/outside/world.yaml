# A small grid world run by the outside plug-in's controller.
engine: grid
arena: {cells: 30, size_m: 3.0}
nest: {cell: [15, 15]}
robots: {count: 2, controller: test.straight}
layout: {type: random, singles: 20}
evaluation: {ticks: 400}
