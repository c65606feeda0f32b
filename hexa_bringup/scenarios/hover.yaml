description: Hover where the vehicle starts (the controllers hold the first state); runs forever.
mode: any
events: []
