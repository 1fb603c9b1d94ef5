"""cheetah-viewer: a local web server that streams the robot's LCM traffic to a three.js page (docs/viewer.md)."""
