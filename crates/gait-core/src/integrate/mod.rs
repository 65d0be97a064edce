//! ODE integrators (filled in by the integrator work).
