"""Step 3, the blade response: modal equations in forward flight, solved periodically.

``blade_model`` (the modal equations of the blade with its aerodynamic loads) uses
``span_quadrature`` (distributed loads along the span) and ``temporal_fe`` (the periodic
response by temporal finite elements).
"""
