"""Between two engine steps: controllers, vessel, winch, towline, energy audit, checks."""
