"""Drake LeafSystems and builder functions of the CrowdSteer world (installed as crowdsteer.systems)."""
