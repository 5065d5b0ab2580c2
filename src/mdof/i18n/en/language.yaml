name: English
order: 2
site_name: Modeling of n-degree-of-freedom systems
site_description: Equations of motion of lumped systems by free-body diagrams and by Lagrange's equations
decimal: "."   # the decimal mark of every number the report writes
