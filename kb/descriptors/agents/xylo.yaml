# Xylo, a receiver (section 2.2.2, section 4.9.3): a 22 in static headless humanoid on a
# support, with ball-and-stick end effectors held 22 in apart.
kind: agent
name: xylo
label: Xylo
agent_type: robot
physical: true
roles: [receiver]
height: 22
arms: 2
mobile: false
can_manipulate: false
has_face: false
has_eyes: false
end_effectors:
  type: ball_and_stick
  count: 2
tactile_sensors:
  end_effectors: false
  head: false
  whole_body: false
  whole_arm: false
receiving:
  arm_gap: 22                # the two arms are held 22 in apart
  rod_diameter: 1.5          # foam-covered rod: our estimate
  approach: front            # its end effectors reach forward (section 6.2.2)
