# Linux platform: SocketCAN backend, fixed-rate loop, ztrack-ecu.
