"""ship_sim: rigid ships on a Tessendorf FFT ocean (thesis chapter 2), ROS 2 node and CLI.

The physics (``spectra``, ``surface``, ``hull``, ``mass``, ``hydrostatics``, ``integrators``,
``control``, ``simulation``) never imports rclpy; ``node`` is the ROS 2 adapter.
"""

__version__ = '0.1.0'
