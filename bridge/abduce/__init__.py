"""abduce"""
