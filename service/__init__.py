"""seatopt's HTTP service and command line, thin skins over :mod:`optim`."""
