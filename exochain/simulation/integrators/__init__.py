"""simulation/integrators."""
