# Hardware abstraction: the CAN frame type, candump log I/O, and (later) ports, clock and storage.
