"""Drake LeafSystems and builders of the CrowdSteer world (installed as crowdsteer.systems)."""
